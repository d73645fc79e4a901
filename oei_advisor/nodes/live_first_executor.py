"""An rclpy executor that keeps the live path on one thread and sends the slow work to another.

rclpy's MultiThreadedExecutor hands every callback to a thread pool; at the advisor's input
rates that dispatch cost is most of the node's CPU (at 50 Hz of inputs the node used 15 % of a
core on it against 9 % on the SingleThreadedExecutor, and the 12x demo fell behind). This one
runs every callback inline, exactly as the SingleThreadedExecutor does, except those of the
callback groups it is given (the what-if services), which go to a thread of their own: a long
patrol plan never holds up an input, the timer or the watchdog (issue 24 item 2). The groups
given are mutually exclusive, so rclpy does not offer their entities again while one runs.
Written against rclpy's public executor API (``wait_for_ready_callbacks``, ``spin_once``).
"""

from __future__ import annotations

from collections.abc import Iterable
from concurrent.futures import ThreadPoolExecutor

from rclpy.callback_groups import CallbackGroup
from rclpy.executors import ConditionReachedException, Executor, ShutdownException, TimeoutException


class LiveFirstExecutor(Executor):
    """Inline for every callback group but ``offloaded``; those on one worker thread."""

    def __init__(self, offloaded: Iterable[CallbackGroup], *, context=None) -> None:
        super().__init__(context=context)
        self._offloaded = list(offloaded)
        self._worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix="what_if")
        self._pending: list = []

    def spin_once(self, timeout_sec: float | None = None) -> None:
        try:
            handler, entity, _node = self.wait_for_ready_callbacks(timeout_sec)
        except (ShutdownException, TimeoutException, ConditionReachedException):
            return
        group = getattr(entity, "callback_group", None)
        if group is not None and any(group is g for g in self._offloaded):
            self._worker.submit(handler)
            self._pending.append(handler)
        else:
            handler()
            if handler.exception() is not None:
                raise handler.exception()
        for task in [t for t in self._pending if t.done()]:
            self._pending.remove(task)
            if task.exception() is not None:   # an offloaded callback's exception, here
                raise task.exception()

    def spin_once_until_future_complete(self, future, timeout_sec: float | None = None
                                        ) -> None:
        future.add_done_callback(lambda _: self.wake())
        self.spin_once(timeout_sec)

    def shutdown(self, timeout_sec: float | None = None) -> bool:
        self._worker.shutdown(wait=False, cancel_futures=True)
        return super().shutdown(timeout_sec)
