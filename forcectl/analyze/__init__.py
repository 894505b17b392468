"""``forcectl analyze``: the force loop analysed before a run (4.20–4.30)."""
