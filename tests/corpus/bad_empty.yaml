# defect: empty file (this comment only) | line: 1 | expect: empty
