import os

os.environ.setdefault("MPLBACKEND", "Agg")

try:  # CI replays the same hypothesis examples every run; local runs keep exploring new ones
    from hypothesis import settings

    settings.register_profile("ci", derandomize=True, deadline=None)
    if os.environ.get("CI"):
        settings.load_profile("ci")
except ImportError:  # pragma: no cover
    pass
