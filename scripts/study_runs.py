"""Runs of `aeolian run --json` for the study scripts, each kept by its scene text in a JSON-lines
cache, so an interrupted study resumes where it stopped and a rerun costs nothing."""
import json
import os
import subprocess


class Runs:
    def __init__(self, binary, cache_path, scene_path):
        self.binary, self.cache_path, self.scene_path = binary, cache_path, scene_path
        self.cache = {}
        if os.path.exists(cache_path):
            for line in open(cache_path):
                e = json.loads(line)
                self.cache[e["scene"]] = e["result"]

    def run(self, text):
        """`{"summary": the run's JSON summary, "cpu_s": its process's user + system CPU}`."""
        if text in self.cache:
            return self.cache[text]
        open(self.scene_path, "w").write(text)
        before = os.times()
        p = subprocess.run([self.binary, "run", self.scene_path, "--json"], capture_output=True, text=True, check=False)
        after = os.times()
        cpu = (after.children_user - before.children_user) + (after.children_system - before.children_system)
        try:
            summary = json.loads(p.stdout)
        except json.JSONDecodeError:
            summary = {"status": "error", "error": p.stderr.strip()}
        result = {"summary": summary, "cpu_s": cpu}
        self.cache[text] = result
        with open(self.cache_path, "a") as f:
            f.write(json.dumps({"scene": text, "result": result}) + "\n")
        return result


def num(o, key, scale=1.0):
    """A figure of a summary, NaN where it is missing or null (a failed or diverged run)."""
    v = o.get(key)
    return scale * v if isinstance(v, (int, float)) else float("nan")


# The paper's conductor, wind model and self-damping law on a plane span: the base of the overnight
# sweep's scenes (examples/paper.toml without its mesh, time and start).
PAPER_SPAN = """[conductor]
preset = "LGJ-500/45-paper"
[span]
length_m = {length}
tension_pct_rts = {pct}
[wind]
model = "scanlan"
speed_mps = {u}
[self_damping]
law = "paper"
h_c = 1000.0
"""
