"""Pure decision core of the advisor (no ROS): inputs -> advisories + status."""

from oei_advisor.advisor.advisor import Advisor
from oei_advisor.advisor.advisories import Advisories
from oei_advisor.advisor.config import AdvisorConfig
from oei_advisor.advisor.inputs import AirDataInput, EngineInput, EngineStateInput
from oei_advisor.enums import Validity

__all__ = ["Advisor", "AdvisorConfig", "Advisories", "AirDataInput", "EngineInput",
           "EngineStateInput", "Validity"]
