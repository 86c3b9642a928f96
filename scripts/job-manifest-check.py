#!/usr/bin/env python3
"""Checks scripts/campaign-job.yaml and scripts/campaign-merge-job.yaml
without a Kubernetes cluster: both parse as YAML, the first is an Indexed
Job whose RAYPROOF_SHARD_COUNT equals its completions, and the containers'
own commands, run here as the Job would run them (one per completion index,
JOB_COMPLETION_INDEX set, /out replaced by a scratch folder, --cases made
small), give shards that the merge Job's command merges.

    scripts/job-manifest-check.py [RAYPROOF] [SCRATCH]

RAYPROOF defaults to target/release/rayproof (its folder is put first on
PATH, as the image's rayproof is), SCRATCH to target/job-manifest-check.
Needs PyYAML (Debian: python3-yaml).
"""

import os
import re
import shutil
import subprocess
import sys

try:
    import yaml
except ImportError:
    sys.exit("job-manifest-check: needs PyYAML (apt-get install python3-yaml)")

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
binary = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else f"{root}/target/release/rayproof")
scratch = os.path.abspath(sys.argv[2] if len(sys.argv) > 2 else f"{root}/target/job-manifest-check")


def load(name):
    docs = list(yaml.safe_load_all(open(f"{root}/scripts/{name}")))
    assert len(docs) == 1 and docs[0]["kind"] == "Job", f"{name}: one Job"
    spec = docs[0]["spec"]
    (container,) = spec["template"]["spec"]["containers"]
    return spec, container


def run(container, env, what):
    """Runs the container's command and args as the kubelet would (no
    $(VAR) references are used), /out mapped to the scratch folder."""
    args = [re.sub(r"/out\b", scratch, a).replace("--cases 100000", "--cases 50") for a in container["args"]]
    r = subprocess.run(container["command"] + args, env=env, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"job-manifest-check: {what} exited {r.returncode}:\n{r.stderr}")
    return r


spec, shard = load("campaign-job.yaml")
assert spec["completionMode"] == "Indexed", "campaign-job.yaml: completionMode Indexed"
count = spec["completions"]
env = {e["name"]: e["value"] for e in shard.get("env", [])}
assert int(env["RAYPROOF_SHARD_COUNT"]) == count, "RAYPROOF_SHARD_COUNT must equal completions"
assert any("--shard auto" in a for a in shard["args"]), "the shards run --shard auto"
_, merge = load("campaign-merge-job.yaml")

shutil.rmtree(scratch, ignore_errors=True)
os.makedirs(scratch)
base = dict(os.environ, PATH=f"{os.path.dirname(binary)}:{os.environ['PATH']}")
base.update(env)
for index in range(count):
    r = run(shard, dict(base, JOB_COMPLETION_INDEX=str(index)), f"shard {index}")
    note = next(line for line in r.stderr.splitlines() if "--shard auto" in line)
    assert f"shard {index}/{count} " in note, note
r = run(merge, base, "the merge")
header = r.stdout.splitlines()[2]
want = ", ".join(f"{k}/{count}" for k in range(count))
assert f"shards {want};" in header, header
print(f"job manifests: YAML parses, Indexed Job of {count}; its pods' commands run here merge to: {header}")
