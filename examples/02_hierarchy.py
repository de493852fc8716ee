"""The paper's hierarchy: a saved "ball_servo" becomes a state of "approach_and_stop".

The higher automaton has two states, the library's ball_servo automaton and the atomic ``stop``,
and one feature, the ball's size in pixels: approach until the ball looks big enough, then stop.
Run after 01: ``.venv/bin/python examples/02_hierarchy.py [LIBRARY.json]``
"""

import sys

from hfa import Automaton
from hfa.behaviors import Stop
from hfa.demo import demonstrate, run_episode
from hfa.library import Library
from hfa.toy import FEATURES, ToyWorld

BIG_PX = 4000.0  # the toy camera sees the ball this big from 0.5 m


class StopWhenBig:
    """The demonstrator: approach, and stop once the ball looks big."""

    def choose(self, current: str, features: dict) -> str:
        return "halt" if features["ball_size"] >= BIG_PX else "approach"


def main(path: str = "toy-library.json") -> None:
    lib = Library(path)
    auto = Automaton("approach_and_stop", {"approach": lib.load("ball_servo"), "halt": Stop()}, [FEATURES[1]])
    demonstrate(auto, ToyWorld(), seeds=list(range(6)), n_training=2, demonstrator=StopWhenBig())
    lib.save(auto)
    world = ToyWorld()
    world.reset(seed=11)
    run_episode(lib.load("approach_and_stop"), world, time_limit_s=60)
    print(f"{len(auto.examples)} examples; from a new start the robot stopped {world.distance():.2f} m from the ball")


if __name__ == "__main__":
    main(*sys.argv[1:])
