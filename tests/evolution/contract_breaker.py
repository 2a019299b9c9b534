#!/usr/bin/python3
"""A trainer that breaks the external-trainer contract on purpose, one way
per mode, so tests can check that each breach fails its individual with the
reason (docs/tasks.md). Usage: contract_breaker.py MODE OUT SEED STEPS TASK"""
import json
import os
import sys

mode, out, seed, steps, task = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
os.makedirs(out, exist_ok=True)
good = {"status": "ok", "task": task, "steps": steps, "seed": seed, "fitness": 0.5}


def write(result=None, text=None):
    with open(os.path.join(out, "result.json"), "w") as f:
        f.write(text if text is not None else json.dumps(result))


def video(name, data):
    with open(os.path.join(out, name), "wb") as f:
        f.write(data)


if mode == "no_result":
    pass
elif mode == "malformed":
    write(text='{"status": "ok", "fitness": ')
elif mode == "no_fitness":
    write({k: v for k, v in good.items() if k != "fitness"})
elif mode == "wrong_seed":
    write(dict(good, seed=seed + 1))
elif mode == "future_version":
    write(dict(good, version=2))
elif mode == "bad_version":
    write(dict(good, version="one"))
elif mode == "bad_video":
    video("video_0.webm", b"<html>not a video</html>")
    write(dict(good, videos=["video_0.webm"]))
elif mode == "missing_video":
    write(dict(good, videos=["video_0.webm"]))
elif mode == "video":
    video("video_0.webm", bytes([0x1A, 0x45, 0xDF, 0xA3]) + b"\x00" * 60)
    write(dict(good, videos=["video_0.webm"], version=1))
else:
    sys.exit(f"contract_breaker: unknown mode {mode}")
