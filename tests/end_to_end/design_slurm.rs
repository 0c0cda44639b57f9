//! The design search on a real Slurm: a one-node cluster started here (munged, slurmctld and
//! slurmd as root, state, spool and sockets in a temporary folder), the shipped
//! `deploy/slurm/submit.sh` submitting the array of parts and the merge that depends on it
//! through `sbatch`, and the merged outputs compared with the unsharded search byte for byte.
//! Every daemon started is stopped by its pid, on failure too.
//!
//! Ignored by `cargo test`: `.ci/run` runs it (`cargo test --release --test end_to_end design_slurm:: --
//! --ignored`). Where `slurm-wlm` and `munge` are missing, or not run as root, it prints why and
//! passes, unless the environment variable `CI` is set: then it fails.

#![cfg(unix)]

use crate::design_support::{SEARCH, assert_same_outputs};

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_gearphase");

/// The search (`design_support::SEARCH`) in 3 parts.
const PARTS: usize = 3;

/// Skip (or fail under `CI`) with `why`.
fn skip(why: &str) {
    if std::env::var_os("CI").is_some() {
        panic!("the Slurm test cannot run under CI: {why}");
    }
    println!("skipped: {why}");
}

fn on_path(tool: &str) -> bool {
    std::env::var_os("PATH").is_some_and(|p| {
        std::env::split_paths(&p).any(|d| d.join(tool).is_file())
            || ["/usr/sbin", "/sbin"]
                .iter()
                .any(|d| Path::new(d).join(tool).is_file())
    })
}

/// The full path of `tool` (the daemons live in /usr/sbin, which a user's PATH may lack).
fn which(tool: &str) -> PathBuf {
    let mut dirs: Vec<PathBuf> = std::env::var_os("PATH")
        .map(|p| std::env::split_paths(&p).collect())
        .unwrap_or_default();
    dirs.extend([PathBuf::from("/usr/sbin"), PathBuf::from("/sbin")]);
    dirs.into_iter()
        .map(|d| d.join(tool))
        .find(|p| p.is_file())
        .unwrap_or_else(|| PathBuf::from(tool))
}

fn is_root() -> bool {
    std::fs::read_to_string("/proc/self/status").is_ok_and(|s| {
        s.lines()
            .find(|l| l.starts_with("Uid:"))
            .and_then(|l| l.split_whitespace().nth(1))
            == Some("0")
    })
}

/// Two free TCP ports for slurmctld and slurmd.
fn free_ports() -> (u16, u16) {
    let a = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let b = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    (
        a.local_addr().unwrap().port(),
        b.local_addr().unwrap().port(),
    )
}

/// The daemons this test started and the jobs it submitted: cancelled and stopped on drop,
/// by id, whatever ended the test.
struct Cluster {
    dir: PathBuf,
    conf: PathBuf,
    daemons: Vec<(&'static str, Child)>,
    jobs: Vec<String>,
}

impl Cluster {
    fn command(&self, tool: &str) -> Command {
        let mut c = Command::new(which(tool));
        c.env("SLURM_CONF", &self.conf).current_dir(&self.dir);
        c
    }

    fn spawn(&mut self, name: &'static str, mut c: Command) {
        let log = std::fs::File::create(self.dir.join(format!("{name}.out"))).unwrap();
        let child = c
            .stdin(Stdio::null())
            .stdout(log.try_clone().unwrap())
            .stderr(log)
            .spawn()
            .unwrap_or_else(|e| panic!("{name} does not start: {e}"));
        self.daemons.push((name, child));
    }

    /// Every daemon's log, for a failure message.
    fn logs(&self) -> String {
        let mut text = String::new();
        for entry in std::fs::read_dir(&self.dir).unwrap().flatten() {
            let p = entry.path();
            if p.extension().is_some_and(|e| e == "out" || e == "log") {
                let body = std::fs::read_to_string(&p).unwrap_or_default();
                let tail: Vec<&str> = body.lines().rev().take(30).collect();
                text += &format!("\n== {}\n", p.display());
                for l in tail.into_iter().rev() {
                    text += l;
                    text.push('\n');
                }
            }
        }
        text
    }

    fn state_of(&self, job: &str) -> String {
        let out = self
            .command("scontrol")
            .args(["show", "job", job])
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        text.split_whitespace()
            .find_map(|f| f.strip_prefix("JobState="))
            .unwrap_or("UNKNOWN")
            .to_string()
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        for job in &self.jobs {
            let _ = self.command("scancel").arg(job).output();
        }
        // slurmd first (it ends the job steps it runs), munged last (the others authenticate)
        for (_, child) in self.daemons.iter_mut().rev() {
            let _ = Command::new("kill")
                .args(["-TERM", &child.id().to_string()])
                .output();
            let start = Instant::now();
            while start.elapsed() < Duration::from_secs(10) {
                if child.try_wait().ok().flatten().is_some() {
                    break;
                }
                std::thread::sleep(Duration::from_millis(50));
            }
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

/// Start munged, slurmctld and slurmd in `dir`, and wait until the node is idle.
fn start_cluster(dir: &Path) -> Cluster {
    let host = String::from_utf8(Command::new("hostname").output().unwrap().stdout)
        .unwrap()
        .trim()
        .to_string();
    for sub in ["state", "spool"] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
    }
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(dir, std::fs::Permissions::from_mode(0o711)).unwrap();
    let key = dir.join("munge.key");
    let mut bytes = vec![0u8; 1024];
    std::io::Read::read_exact(
        &mut std::fs::File::open("/dev/urandom").unwrap(),
        &mut bytes,
    )
    .unwrap();
    std::fs::write(&key, &bytes).unwrap();
    std::fs::set_permissions(&key, std::fs::Permissions::from_mode(0o600)).unwrap();
    let socket = dir.join("munge.sock");
    let (ctld, slurmd) = free_ports();
    let d = dir.display();
    let conf = dir.join("slurm.conf");
    std::fs::write(
        &conf,
        format!(
            "ClusterName=gearphase-test\nSlurmctldHost={host}\nSlurmctldPort={ctld}\n\
             SlurmdPort={slurmd}\nAuthType=auth/munge\nAuthInfo=socket={}\nCredType=cred/munge\n\
             SlurmUser=root\nSlurmdUser=root\nStateSaveLocation={d}/state\n\
             SlurmdSpoolDir={d}/spool\nSlurmctldPidFile={d}/slurmctld.pid\n\
             SlurmdPidFile={d}/slurmd.pid\nSlurmctldLogFile={d}/slurmctld.log\n\
             SlurmdLogFile={d}/slurmd.log\nProctrackType=proctrack/linuxproc\n\
             TaskPlugin=task/none\nSelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n\
             SchedulerType=sched/backfill\nReturnToService=2\nMpiDefault=none\n\
             JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n\
             NodeName={host} CPUs=2 State=UNKNOWN\n\
             PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP\n",
            socket.display()
        ),
    )
    .unwrap();
    let mut cluster = Cluster {
        dir: dir.into(),
        conf: conf.clone(),
        daemons: Vec::new(),
        jobs: Vec::new(),
    };
    let mut munged = Command::new(which("munged"));
    munged
        .arg("--foreground")
        .arg("--force")
        .arg(format!("--key-file={}", key.display()))
        .arg(format!("--socket={}", socket.display()))
        .arg(format!("--pid-file={d}/munged.pid"))
        .arg(format!("--log-file={d}/munged.log"))
        .arg(format!("--seed-file={d}/munged.seed"));
    cluster.spawn("munged", munged);
    wait_for(
        &cluster,
        "the munge socket",
        Duration::from_secs(20),
        || socket.exists(),
    );
    let mut c = cluster.command("slurmctld");
    c.args(["-D", "-c", "-f"]).arg(&conf);
    cluster.spawn("slurmctld", c);
    let mut c = cluster.command("slurmd");
    c.args(["-D", "-f"]).arg(&conf);
    cluster.spawn("slurmd", c);
    let idle = || {
        cluster
            .command("sinfo")
            .args(["-h", "-o", "%t"])
            .output()
            .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "idle")
    };
    wait_for(&cluster, "an idle node", Duration::from_secs(90), idle);
    cluster
}

fn wait_for(cluster: &Cluster, what: &str, limit: Duration, mut ready: impl FnMut() -> bool) {
    let start = Instant::now();
    while !ready() {
        assert!(
            start.elapsed() < limit,
            "no {what} after {limit:?}:{}",
            cluster.logs()
        );
        std::thread::sleep(Duration::from_millis(200));
    }
}

fn assert_ok(out: &Output, what: &str) {
    assert!(
        out.status.success(),
        "{what}: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
#[ignore = "starts a Slurm cluster; .ci/run runs it"]
fn a_search_sharded_on_slurm_merges_to_the_unsharded_outputs() {
    let missing: Vec<&str> = [
        "munged",
        "slurmctld",
        "slurmd",
        "sbatch",
        "scontrol",
        "sinfo",
    ]
    .into_iter()
    .filter(|t| !on_path(t))
    .collect();
    if !missing.is_empty() {
        return skip(&format!(
            "{} not installed (apt-get install slurm-wlm munge)",
            missing.join(", ")
        ));
    }
    if !is_root() {
        return skip("the one-node cluster runs its daemons as root");
    }
    let dir = std::env::temp_dir().join(format!("gearphase-slurm-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let whole = dir.join("whole");
    let out = Command::new(BIN)
        .args(SEARCH)
        .arg("--out")
        .arg(&whole)
        .output()
        .unwrap();
    assert_ok(&out, "the unsharded search");

    let mut cluster = start_cluster(&dir.join("cluster"));
    let parts = dir.join("parts");
    let submit = Path::new(env!("CARGO_MANIFEST_DIR")).join("deploy/slurm/submit.sh");
    let out = cluster
        .command("bash")
        .arg(&submit)
        .arg(PARTS.to_string())
        .arg(&parts)
        .args(&SEARCH[1..])
        .env("GEARPHASE", BIN)
        .output()
        .unwrap();
    assert_ok(&out, "submit.sh");
    let ids = String::from_utf8_lossy(&out.stdout).to_string();
    let id = |key: &str| {
        ids.split_whitespace()
            .find_map(|f| f.strip_prefix(key))
            .unwrap_or_else(|| panic!("no {key} in '{ids}'"))
            .to_string()
    };
    let (array, merge) = (id("array="), id("merge="));
    cluster.jobs = vec![array.clone(), merge.clone()];
    let start = Instant::now();
    loop {
        let state = cluster.state_of(&merge);
        if state == "COMPLETED" {
            break;
        }
        let over = [
            "FAILED",
            "CANCELLED",
            "TIMEOUT",
            "NODE_FAIL",
            "OUT_OF_MEMORY",
        ];
        let never = cluster
            .command("scontrol")
            .args(["show", "job", &merge])
            .output()
            .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).contains("DependencyNeverSatisfied"));
        assert!(
            !over.contains(&state.as_str()) && !never,
            "the merge job {merge} is {state}{}:{}",
            if never { " (a part failed)" } else { "" },
            cluster.logs()
        );
        assert!(
            start.elapsed() < Duration::from_secs(600),
            "the jobs did not finish in 10 min (merge {state}):{}",
            cluster.logs()
        );
        std::thread::sleep(Duration::from_millis(500));
    }
    for k in 1..=PARTS {
        assert!(parts.join(format!("part-{k}-of-{PARTS}.jsonl")).is_file());
    }
    assert_same_outputs(&whole, &parts);
    // the merge job's output file holds the ranked table
    let log = cluster.dir.join(format!("gearphase-merge-{merge}.out"));
    let table = std::fs::read_to_string(&log).unwrap_or_default();
    assert!(
        table.contains("rank") && table.contains("13 pass every check"),
        "{table}"
    );
    drop(cluster);
    let _ = std::fs::remove_dir_all(&dir);
}
