// MathJax 3 typesets the math that pymdownx.arithmatex (generic mode) wraps in class "arithmatex":
// \( \) inline, \[ \] displayed; \tag{n} numbers an equation as the paper does. The bundle,
// mathjax/tex-svg-full.js beside this file (copied into the site by docs/_hooks/mathjax.py), is
// loaded only by a page that has math.
window.MathJax = {
  tex: {
    inlineMath: [["\\(", "\\)"]],
    displayMath: [["\\[", "\\]"]],
    processEscapes: true,
    processEnvironments: true,
    tags: "none",
  },
  svg: { fontCache: "global" },
  options: {
    ignoreHtmlClass: ".*|",
    processHtmlClass: "arithmatex",
  },
};

(() => {
  const bundle = new URL("mathjax/tex-svg-full.js", document.currentScript.src).href;
  const load = () => {
    if (!document.querySelector(".arithmatex")) return;
    const script = document.createElement("script");
    script.src = bundle;
    script.async = true;
    script.id = "MathJax-script";
    document.head.appendChild(script);
  };
  if (document.readyState === "loading") {
    document.addEventListener("DOMContentLoaded", load);
  } else {
    load();
  }
})();
