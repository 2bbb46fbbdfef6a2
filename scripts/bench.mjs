// npm run bench: set up, build, then print the benchmark figures (see bench/).

import { spawnSync } from "node:child_process";
import path from "node:path";

import { ROOT, setup, VENV_PYTHON, chromiumPath } from "./setup.mjs";

setup({ withBrowser: true });
const env = { ...process.env, CHROMIUM_PATH: chromiumPath() };
const steps = [
  [process.execPath, [path.join("lab", "build", "build.mjs")]],
  [VENV_PYTHON, [path.join("bench", "cpython_runs.py")]],
  [VENV_PYTHON, [path.join("bench", "dynamics_vs_mujoco.py")]],
  [VENV_PYTHON, [path.join("bench", "grading.py")]],
  [VENV_PYTHON, [path.join("bench", "pymunk_world.py")]],
  [VENV_PYTHON, [path.join("bench", "pair_transport.py")]],
  [VENV_PYTHON, [path.join("bench", "pair_lab_engine.py")]],
  [VENV_PYTHON, [path.join("bench", "viewer.py")]],
  [process.execPath, [path.join("bench", "pyodide_runs.mjs")]],
  [process.execPath, [path.join("bench", "page_timing.mjs"), ...process.argv.slice(2)]],
  [process.execPath, [path.join("bench", "exercise_timing.mjs")]],
];
for (const [command, args] of steps) {
  const result = spawnSync(command, args, { cwd: ROOT, stdio: "inherit", env });
  if (result.status !== 0) process.exit(result.status || 1);
}
