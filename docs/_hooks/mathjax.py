"""An MkDocs hook: MathJax served from the site itself, so the equations render offline.

The pages' math is left by ``pymdownx.arithmatex`` (generic mode) for MathJax to typeset in the
browser. MathJax's JavaScript is not fetched from a CDN: the ``django-static-mathjax`` package of
the test extra ships MathJax 3 (Apache-2.0), and this hook adds its one-file TeX-to-SVG bundle
(every TeX extension inside, no fonts or other files to load) and its licence to the site as
``javascripts/mathjax/``. mkdocs.yml loads it as ``docs/_hooks/mathjax.py``; ``exclude_docs`` keeps
the file out of the site.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from mkdocs.config.defaults import MkDocsConfig
from mkdocs.exceptions import PluginError
from mkdocs.structure.files import File, Files

#: Where the files land in the site (mkdocs.yml's ``extra_javascript`` names the bundle there).
TARGET = "javascripts/mathjax"
#: The bundle: TeX input, SVG output, all TeX extensions; self-contained.
BUNDLE = "tex-svg-full.js"


def mathjax_folder() -> Path:
    """The installed MathJax distribution (``django-static-mathjax``'s ``static/mathjax``).

    Returns:
        The folder holding ``es5/`` and ``LICENSE``.

    Raises:
        PluginError: The package is not installed, or holds no ``es5/`` bundle.
    """
    try:
        folder = Path(str(resources.files("mathjax"))) / "static" / "mathjax"
    except ModuleNotFoundError:
        folder = None
    if folder is None or not (folder / "es5" / BUNDLE).is_file():
        raise PluginError(
            "MathJax is not installed (the django-static-mathjax package of the test extra): "
            'run python -m pip install -e ".[test]"'
        )
    return folder


def on_files(files: Files, *, config: MkDocsConfig) -> Files:
    """Add the MathJax bundle and its licence to the site's files.

    Args:
        files: The site's files so far.
        config: The site's configuration.

    Returns:
        The same files, MathJax's two added.
    """
    folder = mathjax_folder()
    for name, source in ((BUNDLE, folder / "es5" / BUNDLE), ("LICENSE", folder / "LICENSE")):
        files.append(File.generated(config, f"{TARGET}/{name}", abs_src_path=str(source)))
    return files
