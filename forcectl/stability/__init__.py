"""The force loop's stability, the maths of (4.20–4.30): its closed-loop poles (``poles``),
F and S, the bandwidth and a tuning (``force_loop``). The command that reports them is
``forcectl analyze`` (``forcectl.analyze``); the force constraint checks its own loop here."""
