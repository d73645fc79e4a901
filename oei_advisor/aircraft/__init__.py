"""Aircraft data files and their validating loader."""

from oei_advisor.aircraft.loader import Aircraft, AircraftDataError, Variant, load_aircraft

__all__ = ["Aircraft", "AircraftDataError", "Variant", "load_aircraft"]
