//! The CPU time of the calling thread (or the whole process), for bench rows judged by CPU
//! time: on a shared machine the wall clock of a run that lasts a fraction of a second is mostly
//! other processes' time.

use std::time::Instant;

/// CPU time the calling thread has run, in seconds: the first field of Linux's
/// `/proc/thread-self/schedstat` (nanoseconds on a CPU, user and system). `None` where the
/// file is missing or unreadable (another system).
pub fn thread_cpu_seconds() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: u64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns as f64 * 1e-9)
}

/// CPU time of every thread of this process so far, in seconds: the sum of the first fields of
/// `/proc/self/task/*/schedstat`. Threads that have ended are not counted; the grid's rayon
/// workers live as long as the process. `None` where unreadable (another system).
pub fn process_cpu_seconds() -> Option<f64> {
    let mut ns: u64 = 0;
    for task in std::fs::read_dir("/proc/self/task").ok()? {
        let text = std::fs::read_to_string(task.ok()?.path().join("schedstat")).ok()?;
        ns += text.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(ns as f64 * 1e-9)
}

/// Wall and process CPU seconds (every thread's) of one run of `f`.
pub fn timed_process<T>(f: impl FnOnce() -> T) -> (f64, Option<f64>, T) {
    timed_by(process_cpu_seconds, f)
}

/// Wall and CPU seconds of one run of `f` on this thread (CPU `None` where unmeasurable).
pub fn timed<T>(f: impl FnOnce() -> T) -> (f64, Option<f64>, T) {
    timed_by(thread_cpu_seconds, f)
}

/// Wall seconds of one run of `f` and the CPU seconds `clock` counts over it.
fn timed_by<T>(clock: fn() -> Option<f64>, f: impl FnOnce() -> T) -> (f64, Option<f64>, T) {
    let cpu0 = clock();
    let t = Instant::now();
    let out = f();
    let wall = t.elapsed().as_secs_f64();
    let cpu = cpu0.zip(clock()).map(|(a, b)| b - a);
    (wall, cpu, out)
}

/// The best (smallest) wall and CPU seconds of `repeat` runs (at least one), and the last result.
pub fn best_wall_cpu<T>(
    repeat: u32,
    mut f: impl FnMut() -> anyhow::Result<T>,
) -> anyhow::Result<(f64, Option<f64>, T)> {
    let (mut wall, mut cpu, mut out) = (f64::INFINITY, None::<f64>, None);
    for _ in 0..repeat.max(1) {
        let (w, c, r) = timed(&mut f);
        wall = wall.min(w);
        cpu = match (cpu, c) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        out = Some(r?);
    }
    Ok((wall, cpu, out.expect("at least one run")))
}
