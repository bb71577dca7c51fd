"""Command-line entry points (the scripts in scripts/ call these)."""
