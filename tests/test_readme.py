"""The README's Python example runs and says what it claims."""

import re
from pathlib import Path

README = Path(__file__).resolve().parent.parent / "README.md"


def test_readme_python_blocks_run():
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), re.S)
    assert blocks
    for code in blocks:
        ns: dict = {}
        exec(compile(code, "README.md", "exec"), ns)
        if "c" in ns:
            assert ns["c"].count == 4848 and ns["c"].exact
            assert ns["r"].status == "OPTIMAL"
            assert ns["q"].shape == (3, 4)


def test_readme_names_the_two_commands():
    text = README.read_text(encoding="utf-8")
    assert "make reports" in text and "make test" in text
