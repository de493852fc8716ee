"""Train the paper's 4-state ball-servoing automaton in the toy world and save it to a library.

Run: ``.venv/bin/python examples/01_ball_servo.py [LIBRARY.json]``
"""

import sys

from hfa.demo import run_episode, train
from hfa.library import Library
from hfa.toy import ToyWorld


def main(path: str = "toy-library.json") -> None:
    auto = train()  # a scripted demonstrator directs, then corrects, over 12 episodes
    Library(path).save(auto)
    world = ToyWorld()
    world.reset(seed=7, options={"start": "side"})
    result = run_episode(Library(path).load("ball_servo"), world, time_limit_s=120)
    print(f"{len(auto.examples)} examples saved to {path}; from a new start: {result}")


if __name__ == "__main__":
    main(*sys.argv[1:])
