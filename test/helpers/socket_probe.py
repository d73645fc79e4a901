"""Loads something, then reports ready and waits, so a test can inspect its sockets.

    socket_probe.py jsbsim      load the cleaned JSBSim 737 (as the bridge does)
    socket_probe.py listen      open a TCP listener on 127.0.0.1 (the test's negative control)
"""

import socket
import sys
import time

what = sys.argv[1]
keep = None
if what == "jsbsim":
    from oei_advisor.sim.jsbsim_model import InitialConditions, Jsbsim737

    keep = Jsbsim737(InitialConditions())
    keep.step(240)
elif what == "listen":
    keep = socket.socket()
    keep.bind(("127.0.0.1", 0))
    keep.listen()
print("ready", flush=True)
time.sleep(30)
