"""oei_advisor: one-engine-inoperative performance advisor for a B737-300-class twin jet."""

__version__ = "0.1.0"
