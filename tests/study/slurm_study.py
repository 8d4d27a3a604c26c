#!/usr/bin/python3
"""`blendem study --scheduler slurm` against a real Slurm (Debian's slurmctld,
slurmd and munge), started here on this one machine for the test and stopped
after: two cases submitted, one cancelled mid-run (it checkpoints on the
SIGTERM) and submitted again (it resumes), both finish, the report job builds
the reports; `--status` shows each case's state; Slurm unreachable or absent
gives one line naming the command and exit 2, with nothing lost.

usage: slurm_study.py BLENDEM_EXE WORK_DIR
"""
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from cli_cases import Checks, tiny_paddle_case  # noqa: E402

exe, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
check = Checks()
cluster = os.path.join(work, "cluster")
os.makedirs(os.path.join(cluster, "state"))
os.makedirs(os.path.join(cluster, "spool"))
os.chmod(cluster, 0o755)  # munged wants its socket's folders searchable and not writable by others


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


host = socket.gethostname()
conf = os.path.join(cluster, "slurm.conf")
with open(conf, "w") as f:
    f.write(f"""ClusterName=blendemtest
SlurmctldHost={host}(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort={free_port()}
SlurmdPort={free_port()}
AuthType=auth/munge
AuthInfo=socket={cluster}/munge.socket
CredType=cred/munge
StateSaveLocation={cluster}/state
SlurmdSpoolDir={cluster}/spool
SlurmctldPidFile={cluster}/slurmctld.pid
SlurmdPidFile={cluster}/slurmd.pid
SlurmctldLogFile={cluster}/slurmctld.log
SlurmdLogFile={cluster}/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
KillWait=10
MinJobAge=600
NodeName={host} NodeAddr=127.0.0.1 CPUs={os.cpu_count()} State=UNKNOWN
PartitionName=test Nodes={host} Default=YES MaxTime=INFINITE State=UP
""")
env = dict(os.environ, SLURM_CONF=conf)
key = os.path.join(cluster, "munge.key")
with open(key, "wb") as f:
    f.write(os.urandom(1024))
os.chmod(key, 0o600)


def daemon_pid(name):
    try:
        with open(os.path.join(cluster, name)) as f:
            return int(f.read().split()[0])
    except (OSError, ValueError, IndexError):
        return None


def stop_cluster():
    subprocess.run(["scancel", "--user=root"], env=env, capture_output=True)
    for name in ["slurmd.pid", "slurmctld.pid", "munged.pid"]:
        pid = daemon_pid(name)
        if pid:
            try:
                os.kill(pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
    time.sleep(1)


def squeue_ids():
    r = subprocess.run(["squeue", "--noheader", "--format=%i"], env=env, capture_output=True, text=True)
    return r.stdout.split()


def wait_for(what, condition, timeout):
    end = time.time() + timeout
    while time.time() < end:
        if condition():
            return True
        time.sleep(0.5)
    check(False, f"{what} within {timeout} s")
    print(subprocess.run(["squeue", "--format=%i %j %T %r"], env=env, capture_output=True, text=True).stdout)
    for log in ["slurmctld.log", "slurmd.log"]:
        print(log, open(os.path.join(cluster, log), errors="replace").read()[-3000:])
    return False


def study(*args, extra_env=None):
    return subprocess.run([exe, "study", study_file, "--out", out, *args], env=dict(env, **(extra_env or {})),
                          capture_output=True, text=True)


try:
    subprocess.run(["munged", "--force", f"--socket={cluster}/munge.socket", f"--key-file={key}",
                    f"--log-file={cluster}/munged.log", f"--pid-file={cluster}/munged.pid",
                    f"--seed-file={cluster}/munged.seed"], check=True)
    subprocess.run(["slurmctld", "-c"], env=env, check=True)
    subprocess.run(["slurmd", "-c"], env=env, check=True)
    if not wait_for("the node is idle", lambda: "idle" in subprocess.run(
            ["sinfo", "--noheader", "--format=%T"], env=env, capture_output=True, text=True).stdout, 60):
        for log in ["slurmctld.log", "slurmd.log"]:
            print(open(os.path.join(cluster, log)).read()[-2000:])
        raise SystemExit(1)

    with open(os.path.join(work, "base.toml"), "w") as f:
        f.write(tiny_paddle_case(0.5, 0.05))
    study_file = os.path.join(work, "study.toml")
    with open(study_file, "w") as f:
        f.write("""name = "slurm_study"
threads = 1
base = "base.toml"
[matrix]
"simulation.time_step" = ["1e-5 s", "1.1e-5 s"]
[slurm]
time_limit = "10 min"
""")
    out = os.path.join(work, "out")
    cases = ["tiny_time_step1e-5s", "tiny_time_step1.1e-5s"]

    # Submitted: two case jobs and the report job after them.
    r = study("--scheduler", "slurm")
    check(r.returncode == 0, f"submission exits 0, got {r.returncode}: {r.stderr.strip()}")
    print(r.stdout)
    jobs = json.load(open(os.path.join(out, "slurm", "jobs.json")))
    ids = jobs.get("cases", {})
    check(sorted(ids) == sorted(cases), f"jobs.json records both cases: {jobs}")
    check("report" in jobs, f"jobs.json records the report job: {jobs}")

    # A second submission while they wait or run submits nothing again.
    r = study("--scheduler", "slurm")
    check(r.returncode == 0 and r.stdout.count("already queued") + r.stdout.count("already running") == 2 and "submitted as job" not in r.stdout,
          f"a second submission skips the queued jobs and their report job (exit {r.returncode}): {r.stdout}")

    # Cancel the second case once it is running: it checkpoints on the SIGTERM.
    second = os.path.join(out, cases[1])
    wait_for("the second case writes its series", lambda: os.path.exists(os.path.join(second, "series.csv")), 90)
    time.sleep(1)
    subprocess.run(["scancel", ids[cases[1]]], env=env, check=True)
    wait_for("the cancelled job ends", lambda: ids[cases[1]] not in squeue_ids(), 60)
    check(os.path.exists(os.path.join(second, "checkpoint.bin")), "the cancelled case left a checkpoint")
    r = study("--status")
    print(r.stdout)
    check(r.returncode == 0, f"--status exits 0, got {r.returncode}: {r.stderr.strip()}")
    status_line = [line for line in r.stdout.splitlines() if cases[1] in line]
    check(status_line and "checkpoint" in status_line[0], f"--status shows the cancelled case stopped: {status_line}")

    # Submitted again: it resumes (the first case is skipped if it finished,
    # or left alone if it still runs).
    r = study("--scheduler", "slurm")
    print(r.stdout)
    check(r.returncode == 0, f"the resubmission exits 0, got {r.returncode}: {r.stderr.strip()}")
    check("resumes its checkpoint" in r.stdout, f"the cancelled case is submitted to resume: {r.stdout}")
    new_ids = json.load(open(os.path.join(out, "slurm", "jobs.json")))
    report_job = new_ids["report"]
    wait_for("every job ends", lambda: not squeue_ids(), 180)
    for c in cases:
        summary = os.path.join(out, c, "summary.json")
        status = json.load(open(summary)).get("status") if os.path.exists(summary) else None
        check(status == "finished", f"{c} finished, got {status}")
    log = open(os.path.join(second, "run.log"), errors="replace").read()
    check("resuming case" in log, "the second case's run.log shows the resumed run")
    check(os.path.exists(os.path.join(out, "report.html")), "the report job built the study's report")
    check(os.path.exists(os.path.join(out, cases[0], "report.html")), "and each case's")
    r = study("--status")
    check(r.stdout.strip().endswith("2 of 2 finished"), f"--status: 2 of 2 finished: {r.stdout}")
    r = study("--scheduler", "slurm")
    check(r.returncode == 0 and "nothing to submit" in r.stdout, f"a finished study submits nothing: {r.stdout}")
    print(f"report job {report_job}")

    # A case across two MPI ranks as one job (mpirun in the job script), where this build has MPI.
    if "with MPI" in subprocess.run([exe, "--version"], capture_output=True, text=True).stdout:
        ranks_file = os.path.join(work, "ranks.toml")
        with open(os.path.join(work, "ranks_base.toml"), "w") as f:
            f.write(tiny_paddle_case(0.05, 0.025).replace('name = "tiny"', 'name = "tiny2"'))
        with open(ranks_file, "w") as f:
            f.write('name = "slurm_ranks"\nthreads = 1\ncases = ["ranks_base.toml"]\n[slurm]\nranks = 2\n')
        ranks_out = os.path.join(work, "ranks_out")
        root_ok = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1"}
        r = subprocess.run([exe, "study", ranks_file, "--out", ranks_out, "--scheduler", "slurm"],
                           env=dict(env, **root_ok), capture_output=True, text=True)
        check(r.returncode == 0, f"the study of 2 ranks a case is submitted: {r.returncode} {r.stderr.strip()}")
        script = open(os.path.join(ranks_out, "slurm", "tiny2.sh")).read() if os.path.exists(
            os.path.join(ranks_out, "slurm", "tiny2.sh")) else ""
        check("#SBATCH --ntasks=2" in script and "exec mpirun --mca odls_base_sigkill_timeout 50 -np 2 " in script, f"its job script: {script}")
        wait_for("the job of 2 ranks ends", lambda: not squeue_ids(), 180)
        summary = os.path.join(ranks_out, "tiny2", "summary.json")
        got = json.load(open(summary)) if os.path.exists(summary) else {}
        check(got.get("status") == "finished" and got.get("ranks") == 2,
              f"the case ran across 2 ranks under Slurm: {got.get('status')}, {got.get('ranks')} ranks; "
              + (open(os.path.join(ranks_out, "logs", "tiny2.log"), errors="replace").read()[-1500:]
                 if os.path.exists(os.path.join(ranks_out, "logs", "tiny2.log")) else ""))

    # sbatch not on PATH: one line naming it, exit 2, the record unchanged.
    before = open(os.path.join(out, "slurm", "jobs.json")).read()
    shutil.rmtree(os.path.join(out, cases[0]))
    r = study("--scheduler", "slurm", extra_env={"PATH": "/nonexistent"})
    check(r.returncode == 2, f"without sbatch: exit 2, got {r.returncode}")
    check(len(r.stderr.strip().splitlines()) == 1 and "cannot run squeue" in r.stderr,
          f"one line naming the command: {r.stderr.strip()}")
    check(open(os.path.join(out, "slurm", "jobs.json")).read() == before, "jobs.json is unchanged")
finally:
    stop_cluster()

# Slurm down: the command that failed, exit 2, nothing written.
r = study("--scheduler", "slurm")
check(r.returncode == 2, f"with Slurm down: exit 2, got {r.returncode}: {r.stdout} {r.stderr}")
check(len(r.stderr.strip().splitlines()) == 1 and ("squeue" in r.stderr or "sbatch" in r.stderr),
      f"one line naming the command: {r.stderr.strip()}")
check(open(os.path.join(out, "slurm", "jobs.json")).read() == before, "jobs.json is unchanged")
r = study("--status")
check(r.returncode == 2 and "squeue" in r.stderr, f"--status with Slurm down names squeue, exit 2: {r.stderr.strip()}")
check.finish("slurm study: submitted, cancelled, resumed, reported; Slurm's absence refused")
