"""What the bench scripts share: one timed `zpipe render` and the JSON line it prints."""
import json
import subprocess


def last_json_line(text):
    """The last line of `text` that is a JSON object (`--json` prints one after any log)."""
    return json.loads([line for line in text.splitlines() if line.startswith("{")][-1])


def frame_ms(binary, args):
    """`binary render ARGS -o /dev/null --json`: the run's median frame time and its fastest
    frame's, in ms."""
    out = subprocess.run([str(binary), "render", *map(str, args), "-o", "/dev/null", "--json"],
                         check=True, capture_output=True, text=True).stdout
    run = last_json_line(out)
    return run["median_ms"], run["min_ms"]
