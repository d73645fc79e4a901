"""oei-perf: placeholder until the physics core lands."""


def main() -> int:
    return 0
