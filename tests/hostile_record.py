"""Record which hostile cases fail now: ``python tests/hostile_record.py`` (hostile_known.json).

Runs the campaign with ``HOSTILE_RECORD=1`` (no xfail marks), reads the JUnit report and lists
every failing case id with the item of issue 16 (or issue 12 item 3) that fixes it. A case that
is fixed drops out of the file; the strict xfail marks make the suite say so first.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

REASONS = [
    (
        r"--matrices|--euler|--scalar-last|--normalize|--degrees|q_xyzw|q_zwyx|q_samplecols|:m_|:e_",
        "issue 12 item 3: input forms",
    ),
    (r"q_bom", "item 7: BOM handled"),
    (r"antipodal|exactdup|q_near", "item 7 / issue 12 item 3: duplicates refused naming both rows"),
    (r"fifo|devzero|devnull|device|special", "item 2/4: regular files only"),
    (r"deep", "item 2: JSON depth bounded"),
    (r"big|label30|1100|seed", "item 1/2: huge numbers crash"),
    (r"huge\.npy|truncated", "item 2: npy header checked before allocation"),
    (r"complex|datetime|bool|str\.npy", "item 7: only real numeric dtypes"),
    (r"dup_late|r_big", "item 2: O(n^2) validation (time, memory)"),
    (r"validate:invalid", "item 6: validate checks every claim"),
    (r"conflict|ignored", "item 7: options a mode ignores are refused"),
    (r"disk|fsize|readonly|rofs|deleted", "item 1/4: OS errors in one line, nothing left"),
    (r"stdout|encoding|pipe", "item 1: stdout faults in one line"),
    (r"signal|sigint|sigterm|kill", "item 4/5: signals stop cleanly"),
    (r"concurrent|race", "item 4: exclusive creation"),
    (r"stale", "item 4: stale temporaries removed"),
    (r"time-limit|wallclock", "item 3: time limits are wall-clock promises"),
    (r"target|symlink|empty-name|dash", "item 4: output targets"),
]


def reason_for(case_id: str) -> str:
    for pattern, reason in REASONS:
        if re.search(pattern, case_id):
            return reason
    return "item 1: the contract (status, one stderr line, no traceback)"


def main() -> int:
    here = Path(__file__).parent
    with tempfile.TemporaryDirectory() as tmp:
        xml = Path(tmp) / "r.xml"
        env = dict(os.environ, HOSTILE_RECORD="1")
        subprocess.run(
            [
                sys.executable,
                "-m",
                "pytest",
                "-q",
                "-p",
                "no:cacheprovider",
                "--tb=no",
                f"--junitxml={xml}",
                *sorted(str(p) for p in here.glob("test_hostile_*.py")),
            ],
            env=env,
            check=False,
        )
        failed = {}
        for tc in ET.parse(xml).iter("testcase"):
            if tc.find("failure") is not None or tc.find("error") is not None:
                m = re.search(r"\[(.*)\]$", tc.get("name", ""))
                if m:
                    failed[m.group(1)] = reason_for(m.group(1))
    (here / "hostile_known.json").write_text(json.dumps(dict(sorted(failed.items())), indent=1))
    print(f"{len(failed)} cases fail now")
    return 0


if __name__ == "__main__":
    sys.exit(main())
