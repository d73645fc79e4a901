"""Pure decision core of the advisor (no ROS): inputs -> advisories + status."""

from oei_advisor.advisor.core import Advisor, AdvisorConfig, Advisories, Validity
from oei_advisor.advisor.inputs import AirDataInput, EngineInput, EngineStateInput

__all__ = ["Advisor", "AdvisorConfig", "Advisories", "AirDataInput", "EngineInput",
           "EngineStateInput", "Validity"]
