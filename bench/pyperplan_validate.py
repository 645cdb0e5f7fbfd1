"""Second opinion on a faber plan: replay it on pyperplan's own grounding.

usage: python3 pyperplan_validate.py DOMAIN.pddl PROBLEM.pddl PLAN

pyperplan parses and grounds the PDDL itself (relevance pruning off, so a
legal but useless step is still found); each plan step must name one of its
ground operators and be applicable; the goal must hold at the end. faber
writes PDDL names with `-` read as `_`, so names are compared that way.
Exit 0 valid, 1 invalid (the reason on stdout), 2 usage.
"""
import sys

from pyperplan import grounding
from pyperplan.pddl.parser import Parser


def norm(s):
    return " ".join(s.strip().lower().replace("-", "_").replace("(", " ( ").replace(")", " ) ").split())


def main():
    if len(sys.argv) != 4:
        print(__doc__)
        return 2
    dom, prob, plan = sys.argv[1:]
    parser = Parser(dom, prob)
    task = grounding.ground(parser.parse_problem(parser.parse_domain()), remove_statics_from_initial_state=True, remove_irrelevant_operators=False)
    ops = {norm(op.name): op for op in task.operators}
    state = task.initial_state
    steps = [l.split(";")[0].strip() for l in open(plan)]
    steps = [s for s in steps if s]
    for i, s in enumerate(steps):
        op = ops.get(norm(s))
        if op is None:
            print(f"step {i + 1} {s}: not a ground operator of pyperplan's task")
            return 1
        if not op.applicable(state):
            print(f"step {i + 1} {s}: not applicable")
            return 1
        state = op.apply(state)
    if not task.goal_reached(state):
        print("goal not reached")
        return 1
    print(f"valid ({len(steps)} steps)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
