"""``forcectl check``: rerun the baselines (``results/baselines/``) through the series'
executors and test their metrics; JUnit XML and a Markdown summary for CI."""
