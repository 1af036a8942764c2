"""Slurm pieces of ``resusfoam study`` with ``executor = "slurm"``: job script, ``sbatch``, job state, ``scancel``.

One point = one batch job asking for ``--ntasks=np``. The job script sources the OpenFOAM environment
(``$RESUSFOAM_ROOT/.cache/ofenv.sh`` when it exists), exports ``PYTHONPATH`` and ``RESUSFOAM_MPIRUN`` and runs
``python -m resusfoam.foam.study --job POINT_DIR --np N`` with the submitting study's Python. Inside the job the
MPI ranks start through ``srun --mpi=pmix --cpu-bind=cores -n N`` (see docs/slurm.md: Debian's OpenMPI 4.1 has no PMI-1/PMI-2
support, so plain ``srun`` and ``--mpi=pmi2`` fail in ``MPI_Init``; PMIx works). The job writes only
``POINT_DIR/result.json``; the study records the point's status from it.

Accounting (``sacct``) is not needed: the state comes from ``scontrol show job`` (kept ``MinJobAge``, 300 s by
default, after the end); a job that ``scontrol`` no longer knows has ended.
"""
from __future__ import annotations

import os
import resusfoam
import shlex
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

from ..errors import InputError, RunFailure
from .environment import repo_root

__all__ = ["SLURM_KEYS", "check_slurm_options", "job_state", "job_alive", "cancel_jobs", "submit_point",
           "DEFAULT_MPI"]

#: keys of the spec's ``[slurm]`` table
SLURM_KEYS = ("partition", "time", "mpi", "cpu_bind", "sbatch_args")
#: the MPI launcher inside a job: ``srun --mpi=<mpi>``
DEFAULT_MPI = "pmix"
#: ``srun --cpu-bind``: one core per rank (unbound busy-polling ranks lose 10-100x on a loaded node, docs/slurm.md)
DEFAULT_CPU_BIND = "cores"
#: job states after which nothing of the job runs any more
FINISHED = {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "OUT_OF_MEMORY", "BOOT_FAIL", "DEADLINE",
            "PREEMPTED", "SPECIAL_EXIT", "REVOKED", "GONE"}


class SlurmError(RunFailure):
    """A Slurm command failed (message: the command and its output)."""


def check_slurm_options(opts: Any, where: str = "spec: slurm") -> dict[str, Any]:
    if not isinstance(opts, dict):
        raise InputError(where, f"must be a table ({', '.join(SLURM_KEYS)}), got {opts!r}")
    for k, v in opts.items():
        if k not in SLURM_KEYS:
            raise InputError(f"{where}.{k}", f"unknown key (known: {', '.join(SLURM_KEYS)})")
        if k == "sbatch_args":
            if not isinstance(v, list) or not all(isinstance(a, str) for a in v):
                raise InputError(f"{where}.{k}", f"must be a list of strings, got {v!r}")
        elif not isinstance(v, str) or not v.strip():
            raise InputError(f"{where}.{k}", f"must be a non-empty string, got {v!r}")
    return dict(opts)


def _need(cmd: str) -> str:
    exe = shutil.which(cmd)
    if exe is None:
        raise SlurmError(f"executor 'slurm': {cmd} not found on PATH (is this a Slurm submit host? "
                         "scripts/start-slurm.sh brings up a single-node Slurm here)")
    return exe


def _scontrol_fields(jobid: str) -> dict[str, str] | None:
    r = subprocess.run([_need("scontrol"), "show", "job", "-o", str(jobid)], capture_output=True, text=True)
    if r.returncode != 0:
        if "Invalid job id" in r.stderr or "Invalid job id" in r.stdout:
            return None
        raise SlurmError(f"scontrol show job {jobid} failed ({r.returncode}): {r.stderr.strip()}")
    out: dict[str, str] = {}
    for tok in r.stdout.split():
        if "=" in tok:
            k, v = tok.split("=", 1)
            out.setdefault(k, v)
    return out


def job_state(jobid: str) -> tuple[str, str]:
    """(JobState, ExitCode) of a job; ``("GONE", "")`` once Slurm has forgotten it."""
    f = _scontrol_fields(jobid)
    if f is None:
        return "GONE", ""
    return f.get("JobState", "UNKNOWN"), f.get("ExitCode", "")


def job_alive(jobid: str) -> bool:
    """The job is queued, running, or still ending (its processes may live)."""
    return job_state(jobid)[0] not in FINISHED


def cancel_jobs(jobids: list[str], timeout: float = 60.0) -> bool:
    """``scancel`` the jobs that are alive and wait until none is; True if none is left."""
    alive = [j for j in jobids if job_alive(j)]
    if not alive:
        return True
    subprocess.run([_need("scancel"), *alive], capture_output=True, text=True)
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        alive = [j for j in alive if job_alive(j)]
        if not alive:
            return True
        time.sleep(0.5)
    return False


def job_script(pdir: Path, np: int, mpi: str, cpu_bind: str = DEFAULT_CPU_BIND) -> str:
    lib = Path(resusfoam.__file__).resolve().parents[1]
    root = repo_root().resolve()
    ofenv = root / ".cache" / "ofenv.sh"
    q = shlex.quote
    lines = [
        "#!/bin/bash",
        "# written by resusfoam study (executor slurm): one study point",
        "set +u",
        f"if [ -f {q(str(ofenv))} ]; then source {q(str(ofenv))} >/dev/null 2>&1; fi",
        f"export RESUSFOAM_ROOT={q(str(root))}",
        f"export PYTHONPATH={q(str(lib))}${{PYTHONPATH:+:$PYTHONPATH}}",
        f"export RESUSFOAM_MPIRUN={q(f'srun --mpi={mpi} --cpu-bind={cpu_bind}')}",
        "export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1",
        'echo "resusfoam study point on $(hostname) job ${SLURM_JOB_ID} ntasks ${SLURM_NTASKS}"',
        f"exec {q(sys.executable)} -m resusfoam.foam.study --job {q(str(pdir))} --np {int(np)}",
    ]
    return "\n".join(lines) + "\n"


def submit_point(pdir: Path, slug: str, np: int, opts: dict[str, Any]) -> str:
    """Write ``pdir/job.sh`` and submit it; returns the job id."""
    pdir = Path(pdir).resolve()  # the job starts elsewhere
    script = pdir / "job.sh"
    script.write_text(job_script(pdir, np, str(opts.get("mpi", DEFAULT_MPI)),
                                 str(opts.get("cpu_bind", DEFAULT_CPU_BIND))))
    script.chmod(0o755)
    cmd = [_need("sbatch"), "--parsable", f"--job-name=resusfoam-{slug}"[:100], f"--ntasks={int(np)}",
           "--cpus-per-task=1", f"--chdir={pdir}", f"--output={pdir / 'slurm-%j.out'}"]
    if "partition" in opts:
        cmd.append(f"--partition={opts['partition']}")
    if "time" in opts:
        cmd.append(f"--time={opts['time']}")
    cmd += list(opts.get("sbatch_args", []))
    cmd.append(str(script))
    r = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ))
    if r.returncode != 0:
        raise SlurmError(f"{' '.join(map(shlex.quote, cmd))} failed ({r.returncode}): {r.stderr.strip()}")
    return r.stdout.strip().split(";")[0]
