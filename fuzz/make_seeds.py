#!/usr/bin/python3
"""Writes the seed corpora fuzz/corpus/<target>/ from the repository's own files (configs/,
models/) and a few hand-made edge cases; with --cli, also from short runs of a built sloshdock
(eval_state.txt of `eval`, history.csv and resolved_config.yaml of `simulate`).

    /usr/bin/python3 fuzz/make_seeds.py [--cli build-fuzz/apps/sloshdock]

Each seed is named after its source. The prefix byte of the targets that dispatch on it is
written first (see each fuzz_<target>.cc). Re-running rewrites the seeds it makes and leaves
other files (e.g. inputs added by hand) alone.
"""
import argparse
import os
import re
import subprocess
import tempfile
import zipfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CORPUS = os.path.join(ROOT, "fuzz", "corpus")


def read(path):
    with open(os.path.join(ROOT, path), "rb") as f:
        return f.read()


def put(target, name, data):
    folder = os.path.join(CORPUS, target)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data)


def task_config():
    # fuzz_task_config: 0-5 = TaskNames() order, 6-8 = a flown docking policy's task config.
    names = ["pendulum", "docking", "docking_mpc", "docking_residual", "planar_lab", "planar_lab_mpc"]
    for i, name in enumerate(names[1:], start=1):
        put("fuzz_task_config", "configs_tasks_" + name, bytes([i]) + read("configs/tasks/%s.yaml" % name))
    put("fuzz_task_config", "configs_tasks_ablation_docking_mpc_per_step_bonuses",
        bytes([2]) + read("configs/tasks/ablation/docking_mpc_per_step_bonuses.yaml"))
    flown = {"docking/ppo": 6, "docking/sac": 6, "docking/ppo_mpc": 7, "docking/sac_mpc": 7,
             "docking/residual_sac_mpc": 8, "planar_lab/ppo": 4, "planar_lab/ppo_mpc": 5}
    for model, mode in flown.items():
        put("fuzz_task_config", "models_" + model.replace("/", "_") + "_task_config",
            bytes([mode]) + read("models/%s/task_config.yaml" % model))
    put("fuzz_task_config", "edge_pendulum_empty", bytes([0]))
    put("fuzz_task_config", "edge_docking_unknown_key", bytes([1]) + b"task:\n  fil: 0.5\n")
    put("fuzz_task_config", "edge_docking_anchor_alias",
        bytes([1]) + b"tank: &t\n  fill: 0.5\nreward: *t\n")
    put("fuzz_task_config", "edge_planar_flow_lists",
        bytes([4]) + b"task: {mode: test, pushes: {count: 2}}\n")


def command_config():
    # fuzz_command_config: 0 = simulate, 1 = plan/dock, 2 = faults file.
    put("fuzz_command_config", "simulate_docking_fill50", bytes([0]) + read("configs/docking_fill50.yaml"))
    put("fuzz_command_config", "simulate_planar_platform", bytes([0]) + read("configs/planar_platform.yaml"))
    put("fuzz_command_config", "dock_mpc_docking", bytes([1]) + read("configs/mpc_docking.yaml"))
    put("fuzz_command_config", "faults_example", bytes([2]) + read("configs/faults/example.yaml"))
    for name in sorted(os.listdir(os.path.join(ROOT, "configs/faults/robustness"))):
        put("fuzz_command_config", "faults_robustness_" + name[:-5],
            bytes([2]) + read("configs/faults/robustness/" + name))
    put("fuzz_command_config", "edge_simulate_empty", bytes([0]))
    put("fuzz_command_config", "edge_simulate_planar_commands",
        bytes([0]) + b"vehicle: planar\ncommands:\n  - {start: 0, end: 1, wrench: [1, 0, 0]}\n")
    put("fuzz_command_config", "edge_faults_thrusters",
        bytes([2]) + b"faults:\n  thrusters:\n    failed_off: {3: true}\n    thrust_scale: 0.8\n")


def rl_args():
    # fuzz_rl_args: even = PpoArgs, odd = SacArgs.
    for name in sorted(os.listdir(os.path.join(ROOT, "configs/rl"))):
        put("fuzz_rl_args", "configs_rl_" + name[:-5], bytes([0 if name.startswith("ppo") else 1]) +
            read("configs/rl/" + name))
    for model in ["docking/ppo", "docking/sac_mpc", "pendulum/sac_pendulum_seed1", "planar_lab/ppo_mpc"]:
        algo = 0 if os.path.basename(model).startswith("ppo") else 1
        put("fuzz_rl_args", "models_" + model.replace("/", "_") + "_resolved_config",
            bytes([algo]) + read("models/%s/resolved_config.yaml" % model))
    put("fuzz_rl_args", "edge_ppo_empty", bytes([0]))
    put("fuzz_rl_args", "edge_sac_int_list", bytes([1]) + b"hidden: [256, 256]\nseed: 3\n")


def slosh_table():
    for name in ["cfd_calibrated_slosh_table.csv", "sphere_pendulum_first_mode.csv"]:
        put("fuzz_slosh_table", name[:-4], read("configs/reference/" + name))
    put("fuzz_slosh_table", "edge_five_columns_crlf",
        b"# comment\r\nfill_height,volume_fraction,freq_param,slosh_mass_fraction,pendulum_length_over_R\r\n"
        b"0.1,0.05,1.2,0.8,0.5\r\n0.5,0.5,1.1,0.4,0.3\r\n")
    put("fuzz_slosh_table", "edge_eight_columns",
        b"fill_height,volume_fraction,freq_param,slosh_mass_fraction,pendulum_length_over_R,damping_ratio,"
        b"damping_exponent,quadratic_damping\n0.2, 0.1, 1.3, 0.7, 0.45, 0.01, 0.5, 2\n"
        b"1.8, 0.9, 1.9, 0.1, 0.2, 0.02, 0.25, 0\n")


def policy_texts(pt):
    """The meta and normalizer texts and the actor's float bytes of a policy.pt (torch archive)."""
    z = zipfile.ZipFile(os.path.join(ROOT, pt))
    pkl = [n for n in z.namelist() if n.endswith("/data.pkl")][0]
    data = z.read(pkl)
    # Short pickle strings (BINUNICODE: 'X' + 4-byte length): name, value, name, value, ...
    strings = []
    for m in re.finditer(rb"X(....)", data, re.S):
        n = int.from_bytes(m.group(1), "little")
        if 0 < n < 100000 and m.end() + n <= len(data):
            strings.append((m.start(), data[m.end():m.end() + n]))
    texts = {}
    for (_, key), (_, value) in zip(strings, strings[1:]):
        if key in (b"meta", b"normalizer"):
            texts[key] = value
    storage = [n for n in z.namelist() if re.search(r"/data/\d+$", n)][0]
    return texts[b"meta"], texts[b"normalizer"], z.read(storage)


def policy_metadata():
    import json
    for model in ["pendulum/ppo_pendulum_seed1", "pendulum/sac_pendulum_seed1"]:
        meta, normalizer, floats = policy_texts("models/%s/policy.pt" % model)
        d = json.loads(meta)
        widths = [d["input_dim"]] + d["hidden"] + [d["output_dim"]]
        count = sum((a + 1) * b for a, b in zip(widths, widths[1:]))
        put("fuzz_policy_metadata", "models_" + model.replace("/", "_"),
            meta + b"\0" + normalizer + b"\0" + floats[:4 * count])
    # Hand-made: one input, no hidden layer, one output (two floats: weight 1, bias 0).
    meta = (b'{"action_high":[1.0],"action_low":[-1.0],"activation":"relu","algorithm":"sac","ensemble":1,'
            b'"hidden":[],"input_dim":1,"normalize_observations":false,"output_dim":2,"squash":"tanh",'
            b'"task":"pendulum"}')
    normalizer = b"normalizer 1 4547007122018943789 4621819117588971520 0 4607182418800017408"
    floats = bytes.fromhex("0000803f" "00000000" "00000000" "00000000")
    put("fuzz_policy_metadata", "edge_linear_tanh", meta + b"\0" + normalizer + b"\0" + floats)


def cli():
    argvs = {
        "help": ["--help"],
        "simulate": ["simulate", "--config", "configs/docking_fill50.yaml", "--out", "out/simulate"],
        "plan": ["plan", "--config", "configs/mpc_docking.yaml"],
        "dock": ["dock", "--controller", "mpc", "--fill", "0.1,0.5", "--seed", "3", "--episodes", "2"],
        "eval": ["eval", "--task", "docking", "--methods", "mpc,ppo", "--runs", "4", "--fill", "0.3,0.7",
                 "--seed", "5000", "--threads", "2", "--quiet", "--resume", "--slosh-table", "builtin:cfd"],
        "report": ["report", "--in", "out/eval", "--out", "out/report.html"],
        "run": ["run", "--runs", "2", "--seed", "1", "--threads", "1", "--quiet"],
        "cfd_replay": ["cfd", "replay", "--run", "out/dock", "--out", "out/cfd", "--mesh", "coarse"],
        "cfd_calibrate_help": ["cfd", "calibrate", "--help"],
        "train": ["train", "--task", "pendulum", "--algo", "sac", "--steps", "1000", "--print-config"],
        "stabilize": ["stabilize", "--controller", "mpc", "--episodes", "1", "--seed", "2"],
        "eval_policy": ["eval-policy", "--task", "pendulum", "--policy", "p.pt", "--episodes", "1"],
        "bad_option": ["dock", "--fil", "0.5"],
        "equals_syntax": ["eval", "--runs=3", "--fill=0.5", "--methods=mpc"],
    }
    for name, argv in argvs.items():
        put("fuzz_cli", name, b"\0".join(a.encode() for a in argv))


def from_cli(cli_path):
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, ASAN_OPTIONS="detect_leaks=0")
        sim = os.path.join(tmp, "sim")
        subprocess.run([cli_path, "simulate", "--config", os.path.join(ROOT, "configs/docking_fill50.yaml"),
                        "--out", sim], check=True, env=env, stdout=subprocess.DEVNULL)
        config = open(os.path.join(sim, "resolved_config.yaml"), "rb").read()
        history = open(os.path.join(sim, "history.csv"), "rb").read().split(b"\n")
        put("fuzz_replay_history", "simulate_docking_fill50_12_rows", config + b"\0" + b"\n".join(history[:13]) + b"\n")
        # The shortest history the reader accepts (three rows).
        put("fuzz_replay_history", "edge_three_rows", config + b"\0" + b"\n".join(history[:4]) + b"\n")
        out = os.path.join(tmp, "eval")
        subprocess.run([cli_path, "eval", "--task", "docking", "--methods", "mpc", "--runs", "2", "--fill", "0.5",
                        "--seed", "7", "--threads", "1", "--out", out, "--quiet"],
                       check=True, env=env, stdout=subprocess.DEVNULL)
        lines = open(os.path.join(out, "eval_state.txt"), "rb").read().split(b"\n")
        # The fuzz job's fingerprint is "fuzz" (fuzz_eval_state.cc).
        lines[1] = b"job fuzz"
        put("fuzz_eval_state", "eval_docking_mpc_2_runs", b"\n".join(lines))
    put("fuzz_eval_state", "edge_header_only", b"sloshdock-eval-state v1\njob fuzz\n")


def dictionary(target, tokens):
    """fuzz/dict/<target>.dict: one quoted token a line (libFuzzer's -dict format)."""
    folder = os.path.join(ROOT, "fuzz", "dict")
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, target + ".dict"), "w") as f:
        for token in sorted(set(tokens)):
            escaped = "".join(c if 32 <= ord(c) < 127 and c not in '"\\' else "\\x%02x" % ord(c) for c in token)
            f.write('"%s"\n' % escaped)


def yaml_keys(paths):
    keys = []
    for path in paths:
        for line in read(path).decode().splitlines():
            m = re.match(r"^\s*(?:- )?([A-Za-z_][A-Za-z_0-9]*):", line)
            if m:
                keys.append(m.group(1) + ":")
    return keys


YAML_SYNTAX = ["\n  ", "\n- ", ": ", "[", "]", "{", "}", ", ", "&a ", "*a", "!!str ", "!!float ", "'", '"', "# ",
               "---\n", "...\n", "|\n", ">\n", "~", "null", "true", "false", ".nan", ".inf", "-.inf", "1e308",
               "-0", "0x10", "1e-320"]


def dictionaries():
    def files(folder, ext=".yaml"):
        out = []
        for base, _, names in os.walk(os.path.join(ROOT, folder)):
            out += [os.path.relpath(os.path.join(base, n), ROOT) for n in names if n.endswith(ext)]
        return sorted(out)
    dictionary("fuzz_task_config", YAML_SYNTAX + yaml_keys(files("configs/tasks")) +
               ["builtin:cfd", "builtin:sp106", "wrench", "velocity", "train", "test"])
    dictionary("fuzz_command_config", YAML_SYNTAX + yaml_keys(
        ["configs/docking_fill50.yaml", "configs/planar_platform.yaml", "configs/mpc_docking.yaml"] +
        files("configs/faults")) + ["tanker", "planar", "builtin:cfd", "builtin:sp106", "two_body", "cw"])
    dictionary("fuzz_rl_args", YAML_SYNTAX + yaml_keys(files("configs/rl")))
    dictionary("fuzz_slosh_table", ["fill_height", "volume_fraction", "freq_param", "slosh_mass_fraction",
                                    "pendulum_length_over_R", "damping_ratio", "damping_exponent",
                                    "quadratic_damping", ",", "\n", "\r\n", "# ", "nan", "inf", "1e308",
                                    "0x1p-1074", " "])
    dictionary("fuzz_eval_state", ["sloshdock-eval-state v1\n", "job fuzz\n", " ", "\n", "0x1p+0", "0x0p+0",
                                   "nan", "inf", "-1", "9223372036854775807", "18446744073709551616"])
    dictionary("fuzz_policy_metadata", ['"algorithm"', '"task"', '"ensemble"', '"input_dim"', '"hidden"',
                                        '"output_dim"', '"activation"', '"squash"', '"action_low"',
                                        '"action_high"', '"normalize_observations"', '"tanh"', '"relu"',
                                        '"clip"', "normalizer ", "1e300", "2147483647", "-2147483648", "\x00",
                                        "[]", "{}", "true", "false", "null"])
    options = re.findall(r'add_(?:option|flag)\("([^"]+)"', "".join(
        read(os.path.join("apps/sloshdock", n)).decode() for n in os.listdir(os.path.join(ROOT, "apps/sloshdock"))
        if n.endswith(".cc")))
    dictionary("fuzz_cli", [o.split(",")[0] for o in options] +
               ["simulate", "plan", "dock", "eval", "report", "run", "cfd", "replay", "calibrate", "train",
                "eval-policy", "stabilize", "--help", "--", "=", ",", "\x00", "mpc", "ppo", "sac", "ppo-mpc",
                "sac-mpc", "docking", "planar_lab", "pendulum", "coarse", "fine", "nan", "-1", "1e9"])


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--cli", help="a built sloshdock, for the seeds made by runs")
    args = parser.parse_args()
    task_config()
    command_config()
    rl_args()
    slosh_table()
    policy_metadata()
    cli()
    dictionaries()
    if args.cli:
        from_cli(os.path.abspath(args.cli))


if __name__ == "__main__":
    main()
