"""The ROS edge: everything that knows both the ROS message types and the pure core.

- ``conversions``: messages <-> the advisor core's dataclasses;
- ``message_types``: a message class from its ``pkg/msg/Type`` name;
- ``bag_messages``: a bag topic's messages, deserialised;
- ``replay``: a bag's inputs through the advisor core, compared with what was recorded.

The physics (``perf``), the advisor core (``advisor``), the bag format (``bag``) and the report
(``report``) import no ROS; the nodes (``nodes``) and the command lines (``cli``) use this.
"""
