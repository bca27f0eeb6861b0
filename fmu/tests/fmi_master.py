#!/usr/bin/env python3
"""Run the FMUs written by `mii fmu all` with existing FMI masters.

    fmi_master.py validate DIR                 fmpy's checker on every .fmu in DIR
    fmi_master.py fmpy DIR OUT.csv [options]   a coupled run in FMPy (held scheme)
    fmi_master.py libcosim DIR OUT.csv [opts]  the same system in libcosim (FMI 2.0)
    fmi_master.py time DIR                     FMU step throughput (JSON on stdout)

DIR holds the FMUs and system.json (units, connections in exchange order,
default experiment). The FMPy master exchanges once per communication step
in the order of system.json (deck motion to the models, attachment points
to the link, link forces back), then steps every unit: the link force is
held over the step, the scheme of `[run] coupling = "held"`.

Options: --step H (communication step, s; default the case's run.dt; the
motion provider's `step` parameter is set to it), --stop T (s), --fmi2
(use the FMI 2.0 FMUs in FMPy).

The CSV has one row per communication point: t, then for the person and
the load their reaction.* and model channels, then the link tension, all
written with repr() so that they read back exactly.
"""

import argparse
import json
import os
import sys
import time


def load_system(d):
    with open(os.path.join(d, "system.json")) as f:
        return json.load(f)


def columns(units, md):
    """The recorded outputs: (role, name) in the order of the CSV."""
    cols = []
    for role in ("person", "load"):
        if role not in units:
            continue
        names = [v.name for v in md[role].modelVariables if v.causality == "output"]
        cols += [(role, n) for n in names
                 if n.startswith("reaction.") or not (n.startswith("attach.") or n in ("fallen", "events"))]
    if "link" in units:
        cols.append(("link", "tension"))
    return cols


def cmd_validate(args):
    from fmpy.validation import validate_fmu
    bad = 0
    names = sorted(f for f in os.listdir(args.dir) if f.endswith(".fmu"))
    if not names:
        print(f"no .fmu in {args.dir}", file=sys.stderr)
        return 2
    for f in names:
        problems = validate_fmu(os.path.join(args.dir, f))
        if problems:
            bad += 1
            print(f"{f}: {len(problems)} problem(s)")
            for p in problems:
                print(f"  {p}")
        else:
            print(f"{f}: ok")
    return 1 if bad else 0


class Fmpy:
    """The units of system.json in FMPy."""

    def __init__(self, d, system, fmi2):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave
        from fmpy.fmi3 import FMU3Slave
        self.fmi2 = fmi2
        self.md, self.fmu, self.vr = {}, {}, {}
        for u in system["units"]:
            role = u["role"]
            path = os.path.join(d, u["fmu2" if fmi2 else "fmu"])
            md = read_model_description(path)
            cls = FMU2Slave if fmi2 else FMU3Slave
            fmu = cls(guid=md.guid, unzipDirectory=extract(path),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=role)
            fmu.instantiate()
            self.md[role], self.fmu[role] = md, fmu
            self.vr[role] = {v.name: v.valueReference for v in md.modelVariables}
        # Connections grouped by (from, to), in exchange order.
        self.groups = []
        for c in system["connections"]:
            key = (c["from"], c["to"])
            if not self.groups or self.groups[-1][0] != key:
                self.groups.append((key, [], []))
            self.groups[-1][1].append(self.vr[c["from"]][c["output"]])
            self.groups[-1][2].append(self.vr[c["to"]][c["input"]])

    def get(self, role, vrs):
        f = self.fmu[role]
        return f.getReal(vrs) if self.fmi2 else f.getFloat64(vrs)

    def set(self, role, vrs, values):
        f = self.fmu[role]
        if self.fmi2:
            f.setReal(vrs, values)
        else:
            f.setFloat64(vrs, values)

    def initialize(self, t0, step):
        if "motion" in self.fmu:
            self.set("motion", [self.vr["motion"]["step"]], [step])
        for f in self.fmu.values():
            if self.fmi2:
                f.setupExperiment(startTime=t0)
                f.enterInitializationMode()
            else:
                f.enterInitializationMode(startTime=t0)
        for f in self.fmu.values():
            f.exitInitializationMode()

    def exchange(self):
        for (src, dst), ovr, ivr in self.groups:
            self.set(dst, ivr, self.get(src, ovr))

    def step(self, t, h):
        for f in self.fmu.values():
            f.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def close(self):
        for f in self.fmu.values():
            f.terminate()
            f.freeInstance()


def run_fmpy(d, step, stop, fmi2):
    system = load_system(d)
    t0 = system["start"]
    h = step or system["step"]
    t_end = system["stop"] if stop is None else stop
    n = int(round((t_end - t0) / h))
    m = Fmpy(d, system, fmi2)
    cols = columns(m.fmu, m.md)
    by_role = {}
    for i, (r, name) in enumerate(cols):
        by_role.setdefault(r, ([], []))
        by_role[r][0].append(i)
        by_role[r][1].append(m.vr[r][name])
    m.initialize(t0, h)
    rows = []

    def record(t):
        row = [0.0] * len(cols)
        for r, (idx, vrs) in by_role.items():
            for i, v in zip(idx, m.get(r, vrs)):
                row[i] = v
        rows.append([t] + row)

    m.exchange()
    record(t0)
    for i in range(n):
        t = t0 + i * h
        m.step(t, h)
        m.exchange()
        record(t0 + (i + 1) * h)
    m.close()
    return ["t"] + [f"{r}.{c}" for r, c in cols], rows


def write_csv(path, header, rows):
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(repr(float(x)) for x in r) + "\n")


def cmd_fmpy(args):
    header, rows = run_fmpy(args.dir, args.step, args.stop, args.fmi2)
    write_csv(args.out, header, rows)
    print(f"fmpy: {len(rows)} rows -> {args.out}")
    return 0


def cmd_libcosim(args):
    from fmpy import read_model_description
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave
    system = load_system(args.dir)
    h = args.step or system["step"]
    t0 = system["start"]
    t_end = system["stop"] if args.stop is None else args.stop
    n = int(round((t_end - t0) / h))
    ns = int(round(h * 1e9))
    ex = CosimExecution.from_step_size(step_size=ns)
    index, md, vr = {}, {}, {}
    for u in system["units"]:
        role = u["role"]
        path = os.path.join(args.dir, u["fmu2"])
        md[role] = read_model_description(path)
        vr[role] = {v.name: v.valueReference for v in md[role].modelVariables}
        index[role] = ex.add_local_slave(CosimLocalSlave(fmu_path=path, instance_name=role))
        if index[role] < 0:
            print(f"libcosim refused {path}", file=sys.stderr)
            return 1
    if not ex.real_initial_value(index["motion"], vr["motion"]["step"], h):
        print("libcosim: cannot set the motion provider's step", file=sys.stderr)
        return 1
    for c in system["connections"]:
        rc = ex.connect_real_variables(index[c["from"]], vr[c["from"]][c["output"]],
                                       index[c["to"]], vr[c["to"]][c["input"]])
        if rc != 0:
            print(f"libcosim: cannot connect {c}", file=sys.stderr)
            return 1
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    cols = columns(index, md)
    rows = []

    def record(t):
        row = [t]
        for r, name in cols:
            row += obs.last_real_values(index[r], [vr[r][name]])
        rows.append(row)

    for i in range(n):
        if not ex.step(1):
            print(f"libcosim: step {i} failed", file=sys.stderr)
            return 1
        record(t0 + (i + 1) * h)
    write_csv(args.out, ["t"] + [f"{r}.{c}" for r, c in cols], rows)
    print(f"libcosim: {len(rows)} rows -> {args.out}")
    return 0


def cmd_time(args):
    """Seconds per communication step of the coupled FMU system in FMPy, and
    of each unit alone (step only, no exchange)."""
    system = load_system(args.dir)
    h = system["step"]
    n = args.steps
    m = Fmpy(args.dir, system, False)
    m.initialize(system["start"], h)
    m.exchange()
    t0 = system["start"]
    w = time.perf_counter()
    for i in range(n):
        m.step(t0 + i * h, h)
        m.exchange()
    coupled = (time.perf_counter() - w) / n
    m.close()
    per_unit = {}
    for u in system["units"]:
        one = Fmpy(args.dir, {"units": [u], "connections": []}, False)
        one.initialize(t0, h)
        f = one.fmu[u["role"]]
        w = time.perf_counter()
        for i in range(n):
            f.doStep(currentCommunicationPoint=t0 + i * h, communicationStepSize=h)
        per_unit[u["role"]] = (time.perf_counter() - w) / n
        one.close()
    print(json.dumps({"steps": n, "coupled_s_per_step": coupled, "do_step_s": per_unit}))
    return 0


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    v = sub.add_parser("validate")
    v.add_argument("dir")
    for name in ("fmpy", "libcosim"):
        s = sub.add_parser(name)
        s.add_argument("dir")
        s.add_argument("out")
        s.add_argument("--step", type=float)
        s.add_argument("--stop", type=float)
        s.add_argument("--fmi2", action="store_true")
    t = sub.add_parser("time")
    t.add_argument("dir")
    t.add_argument("--steps", type=int, default=2000)
    args = p.parse_args()
    return {"validate": cmd_validate, "fmpy": cmd_fmpy, "libcosim": cmd_libcosim, "time": cmd_time}[args.cmd](args)


if __name__ == "__main__":
    sys.exit(main())
