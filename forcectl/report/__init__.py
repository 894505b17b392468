"""Metrics, figures and the run report; ``document.Document`` builds every command's report."""
