"""The SLURM profile on a real single-node Slurm (Debian's slurmctld/slurmd/munge packages).

The fixture installs the packages with apt if needed, writes ``/etc/slurm/slurm.conf`` (state,
spool and logs in a temporary folder, free ports on 127.0.0.1; a previous file is restored
afterwards), starts munged, slurmctld and slurmd in the background, waits until the node is
idle and a ``sbatch --wait`` job ran, and stops every daemon it started (by PID, reverse
order) afterwards. (A private ``SLURM_CONF`` does not work: the executor plugin deletes every
``SLURM_*`` variable inside a job, so ``srun`` there reads the default path.) The test runs the
tiny config's sweep through ``workflow/profiles/slurm`` and the same target locally, and
compares the results bit for bit. Facts and traps: ``../shared/notes/slurm-ci.md``.
"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest
import yaml

from .conftest import REPO, TINY

pytestmark = [pytest.mark.slurm, pytest.mark.slow]

PACKAGES = ["munge", "slurmctld", "slurmd", "slurm-client"]
SLURM_CONF = Path("/etc/slurm/slurm.conf")
SLURM_TIMEOUT_S = (
    600  # hard limit of the Snakemake call (`timeout -k`); a run takes ~1-2 min
)


def _run(cmd, *, timeout=60, env=None, check=True):
    proc = subprocess.run(
        cmd, capture_output=True, text=True, timeout=timeout, env=env, check=False
    )
    if check and proc.returncode != 0:
        raise RuntimeError(
            f"{' '.join(map(str, cmd))} failed ({proc.returncode}):\n"
            f"{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
        )
    return proc


def _wait(predicate, *, timeout, what):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return
        time.sleep(0.5)
    raise RuntimeError(f"timed out after {timeout} s waiting for {what}")


def _free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _munge_works():
    if not shutil.which("munge"):
        return False
    try:
        proc = subprocess.run(
            ["munge", "-n"], capture_output=True, timeout=5, check=False
        )
    except subprocess.TimeoutExpired:
        return False
    return proc.returncode == 0


def _install():
    """Install the Slurm packages with apt (skips the test with the reason if it cannot)."""
    if all(shutil.which(b) for b in ("munged", "slurmctld", "slurmd", "sbatch")):
        return
    env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    cmd = ["apt-get", "install", "-y", "-q", "--no-install-recommends", *PACKAGES]
    proc = _run(cmd, timeout=900, env=env, check=False)
    if proc.returncode != 0:  # stale package lists: update once and retry
        _run(["apt-get", "update", "-q"], timeout=900, env=env, check=False)
        proc = _run(cmd, timeout=900, env=env, check=False)
    if proc.returncode != 0:
        pytest.skip(f"cannot install {PACKAGES} with apt-get: {proc.stderr[-500:]}")


def _slurm_conf(state, ctld_port, d_port):
    cpus = os.cpu_count() or 1
    mem_mb = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") // 2**20
    return f"""\
# written by fowtwin tests/workflow/test_slurm.py (temporary single-node cluster)
ClusterName=fowtwinci
SlurmctldHost=localhost
SlurmctldPort={ctld_port}
SlurmdPort={d_port}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SlurmdParameters=config_overrides
ReturnToService=2
MinJobAge=600
MailProg=/bin/true
StateSaveLocation={state}/ctld
SlurmdSpoolDir={state}/slurmd
SlurmctldPidFile={state}/slurmctld.pid
SlurmdPidFile={state}/slurmd.pid
SlurmctldLogFile={state}/slurmctld.log
SlurmdLogFile={state}/slurmd.log
NodeName=localhost NodeAddr=127.0.0.1 CPUs={cpus} RealMemory={int(mem_mb * 0.9)} State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
"""


class _Cluster:
    """Daemons started by this test, stopped by PID in reverse order."""

    def __init__(self):
        self.procs = []  # (name, Popen)
        self.state = Path(tempfile.mkdtemp(prefix="fowtwin-slurm-"))
        self.env = dict(os.environ)
        self.previous_conf = SLURM_CONF.read_bytes() if SLURM_CONF.exists() else None
        self.wrote_conf = False

    def write_conf(self, text):
        SLURM_CONF.parent.mkdir(parents=True, exist_ok=True)
        self.wrote_conf = True
        SLURM_CONF.write_text(text)

    def start(self, name, cmd, **kw):
        log = open(self.state / f"{name}.out", "w")  # noqa: SIM115 (closed in stop)
        proc = subprocess.Popen(
            cmd, stdout=log, stderr=subprocess.STDOUT, env=self.env, **kw
        )
        self.procs.append((name, proc, log))
        return proc

    def stop(self):
        if shutil.which("scancel") and self.procs:
            subprocess.run(
                ["scancel", "--full", "--user", str(os.getuid())],
                env=self.env,
                capture_output=True,
                timeout=30,
                check=False,
            )
        for _name, proc, log in reversed(self.procs):
            if proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
                try:
                    proc.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait(timeout=10)
            log.close()
        self.procs.clear()
        if self.wrote_conf:
            if self.previous_conf is None:
                SLURM_CONF.unlink(missing_ok=True)
            else:
                SLURM_CONF.write_bytes(self.previous_conf)
        shutil.rmtree(self.state, ignore_errors=True)

    def check_alive(self):
        dead = [n for n, p, _ in self.procs if p.poll() is not None]
        if dead:
            logs = {
                n: (self.state / f"{n}.out").read_text(errors="replace")[-1500:]
                for n in dead
            }
            raise RuntimeError(f"Slurm daemon(s) {dead} exited: {logs}")


@pytest.fixture(scope="module")
def slurm_cluster():
    """A running single-node Slurm; yields the environment to run its clients in."""
    if os.name != "posix" or os.geteuid() != 0:
        pytest.skip("starting a Slurm cluster needs root")
    if not shutil.which("apt-get"):
        pytest.skip("starting a Slurm cluster needs Debian's apt-get to install it")
    _install()
    if SLURM_CONF.exists():
        probe = _run(["sinfo", "-h"], timeout=30, check=False)
        if probe.returncode == 0:
            pytest.skip(
                f"a Slurm cluster already answers here ({SLURM_CONF}); not touched"
            )
    cluster = _Cluster()
    try:
        if not _munge_works():
            run_dir = Path("/run/munge")
            run_dir.mkdir(parents=True, exist_ok=True)
            shutil.chown(run_dir, "munge", "munge")
            cluster.start(
                "munged",
                [
                    "setpriv",
                    "--reuid=munge",
                    "--regid=munge",
                    "--init-groups",
                    "munged",
                    "--foreground",
                ],
            )
            _wait(_munge_works, timeout=20, what="munged")
        (cluster.state / "ctld").mkdir()
        (cluster.state / "slurmd").mkdir()
        conf = _slurm_conf(cluster.state, _free_port(), _free_port())
        cluster.write_conf(conf)
        cluster.start("slurmctld", ["slurmctld", "-D", "-i"])
        cluster.start("slurmd", ["slurmd", "-D", "-N", "localhost"])

        def idle():
            cluster.check_alive()
            out = _run(["sinfo", "-h", "-o", "%T"], env=cluster.env, check=False)
            return out.returncode == 0 and out.stdout.strip() == "idle"

        _wait(idle, timeout=60, what="the Slurm node to be idle")
        smoke = _run(
            [
                "sbatch",
                "--wait",
                "-o",
                str(cluster.state / "smoke.log"),
                "--wrap",
                "echo ok",
            ],
            env=cluster.env,
            timeout=120,
        )
        assert "Submitted batch job" in smoke.stdout
        assert (cluster.state / "smoke.log").read_text().strip() == "ok"
        yield cluster.env
    finally:
        cluster.stop()


def _small_sweep(path):
    """Config over the tiny one: its sweep with one seed (two points), to keep the test short."""
    sweep = yaml.safe_load(TINY.read_text())["sweeps"]["ramp_seed"]
    seed = sweep["parameters"]["seed"]["values"][:1]
    path.write_text(
        yaml.safe_dump(
            {"sweeps": {"ramp_seed": {"parameters": {"seed": {"values": seed}}}}}
        )
    )
    return len(sweep["parameters"]["ramp_s"]["values"]) * len(seed)


def _snakemake(workdir, *args, env, timeout):
    cmd = [
        "timeout",
        "-k",
        "20",
        str(timeout),
        sys.executable,
        "-m",
        "snakemake",
        "-s",
        str(REPO / "Snakefile"),
        "-d",
        str(workdir),
        "--configfile",
        str(TINY),
        str(workdir.parent / "small_sweep.yaml"),
        *args,
    ]
    workdir.mkdir(parents=True, exist_ok=True)
    proc = subprocess.run(
        cmd,
        cwd=workdir,
        capture_output=True,
        text=True,
        env={**env, "PYTHONHASHSEED": "0"},
        timeout=timeout + 60,
        check=False,
    )
    if proc.returncode != 0:
        raise AssertionError(
            f"snakemake {' '.join(args)} failed ({proc.returncode}; 124 = timed out):\n"
            f"{proc.stdout[-6000:]}\n{proc.stderr[-6000:]}"
        )
    return proc.stdout + proc.stderr


def _digests(root):
    return {
        str(p.relative_to(root)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted((root / "results").rglob("*"))
        if p.is_file()
    }


def test_sweep_through_slurm_equals_local_run(slurm_cluster, tmp_path):
    env = slurm_cluster
    wd_slurm, wd_local = tmp_path / "slurm", tmp_path / "local"
    points = _small_sweep(tmp_path / "small_sweep.yaml")
    log = _snakemake(
        wd_slurm,
        "--profile",
        str(REPO / "workflow" / "profiles" / "slurm"),
        "--slurm-status-command",
        "squeue",
        "--slurm-init-seconds-before-status-checks",
        "5",
        "--jobs",
        "4",
        "sweeps",
        env=env,
        timeout=SLURM_TIMEOUT_S,
    )
    ids = re.findall(r"has been submitted with SLURM jobid (\d+)", log)
    # one job per sweep point (its test train), then the aggregate and the figure, which the
    # profile groups into one job
    assert len(ids) == points + 1, log[-4000:]
    assert len(set(ids)) == len(ids)
    for jobid in ids:
        show = _run(["scontrol", "show", "job", jobid], env=env).stdout
        assert "JobState=COMPLETED" in show, show
        assert list((wd_slurm / "logs" / "slurm").rglob(f"{jobid}.log")), jobid

    _snakemake(
        wd_local,
        "--profile",
        str(REPO / "workflow" / "profiles" / "local"),
        "--cores",
        "2",
        "sweeps",
        env=env,
        timeout=SLURM_TIMEOUT_S,
    )
    a, b = _digests(wd_slurm), _digests(wd_local)
    assert "results/sweeps/ramp_seed.nc" in a
    assert a.keys() == b.keys()
    differing = [k for k in a if a[k] != b[k]]
    assert not differing, f"Slurm and local results differ: {differing}"
