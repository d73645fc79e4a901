"""Simulated aircraft (JSBSim) and our own autopilot. No ROS import."""
