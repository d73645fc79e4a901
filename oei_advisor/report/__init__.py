"""Mission analysis and reports from bags."""
