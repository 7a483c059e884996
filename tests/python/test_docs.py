"""docs/PYTHON.md says what the module does (issue 22 found its error example and a figure
caption stale): each error of the example is the message fragsim.config gives (the text before
a trailing "..." is its start), and the caption of the eta sweep's figure names the radius and the
events per value that examples/python/eta_sweep.py uses."""
import re
from pathlib import Path

import pytest

import fragsim

ROOT = Path(__file__).resolve().parents[2]
DOC = (ROOT / "docs" / "PYTHON.md").read_text()


def words(text):
    return " ".join(text.split())


def error_examples():
    """(expression, documented message) of the block that follows "Bad input raises"."""
    block = DOC[DOC.index("Bad input raises"):]
    block = block[block.index("```python") + len("```python"):]
    block = block[:block.index("```")]
    out = []
    for chunk in block.split(">>> ")[1:]:
        expr, _, message = chunk.partition("\n")
        message = words(message)
        assert message.startswith("fragsim.ConfigError: "), chunk
        out.append((expr.strip(), message[len("fragsim.ConfigError: "):]))
    return out


def test_the_doc_has_error_examples():
    assert len(error_examples()) >= 3


@pytest.mark.parametrize("expr,documented", error_examples())
def test_each_documented_error_is_the_message_given(expr, documented):
    with pytest.raises(fragsim.ConfigError) as e:
        eval(expr, {"fragsim": fragsim})
    got = words(str(e.value))
    if documented.endswith(" ..."):
        assert got.startswith(documented[:-4]), f"\ndoc: {documented}\ngot: {got}"
    else:
        assert got == documented, f"\ndoc: {documented}\ngot: {got}"


def test_the_sweep_figure_caption_matches_the_script():
    script = (ROOT / "examples" / "python" / "eta_sweep.py").read_text()
    R = float(re.search(r"^R = ([0-9.]+)", script, re.M).group(1))
    seeds = re.search(r"^SEEDS = \[([^\]]*)\]", script, re.M).group(1)
    n = len([s for s in seeds.split(",") if s.strip()])
    caption = re.search(r"!\[([^\]]*)\]\(images/python_sweep.png\)", DOC).group(1)
    assert f"R = {R:g} cm" in caption, caption
    assert f"{n} events per value" in caption, caption
