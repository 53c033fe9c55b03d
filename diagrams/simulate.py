"""Runs one named scenario: load, build, simulate, write outputs.

    python diagrams/simulate.py --scenario_name stand_push --out out
"""

import argparse

from quad_drake.cli import add_scenario_arguments
from quad_drake.scenario import load_scenario
from quad_drake.simulation import run_scenario


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    add_scenario_arguments(parser)
    parser.add_argument("--out", default="out")
    args = parser.parse_args()
    scenario = load_scenario(args.scenario_file, args.scenario_name,
                             args.scenario_text)
    summary = run_scenario(scenario, f"{args.out}/{args.scenario_name}",
                           args.scenario_name)
    print(summary["status"])


if __name__ == "__main__":
    main()
