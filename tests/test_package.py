"""The package as a user meets it: import cost, laziness, the console script."""
import subprocess
import sys

import pytest


def _run(code: str) -> str:
    return subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True).stdout


def test_import_is_cheap_and_lazy():
    out = _run(
        "import sys, time; t = time.perf_counter(); import callitools; dt = time.perf_counter() - t;"
        "heavy = [m for m in ('pinocchio', 'meshcat', 'matplotlib', 'skimage', 'sklearn') if m in sys.modules];"
        "print(dt); print(','.join(heavy))"
    )
    dt, heavy = out.splitlines()[0], (out.splitlines() + [""])[1]
    assert heavy == "", f"import callitools pulled in {heavy}"
    assert float(dt) < 0.5


def test_console_script_help():
    res = subprocess.run([sys.executable, "-m", "callitools", "--help"], capture_output=True, text=True)
    assert res.returncode == 0
    for command in ("figures", "extract", "demo", "draw", "learn", "animate"):
        assert command in res.stdout


def test_unknown_attribute():
    import callitools

    with pytest.raises(AttributeError):
        callitools.no_such_thing  # noqa: B018


def test_py_typed_shipped():
    from importlib.resources import files

    assert files("callitools").joinpath("py.typed").is_file()
