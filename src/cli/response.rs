//! `gearphase spectrum` and `gearphase response`: the steady state at one Omega for one or more
//! phases, as a Hann-windowed FFT (the paper's Fig. 8) or a time response (Figs. 5 and 7), in
//! CSV and plots.

use std::path::{Path, PathBuf};

use clap::{ArgAction, Args};
use rayon::prelude::*;

use gearphase::io::{DIR_LOCK_FILE, OutputLock};
use gearphase::measure::{Spectrum, SpectrumAnalyzer, SteadyState, mesh_harmonics};
use gearphase::stage::{PerStage, Stage};
use gearphase::steady_state;
use gearphase::{Model, OperatingPoint};

use gearphase::numfmt::num;
use gearphase::provenance::Provenance;
use gearphase::units::{SPEED_COLUMNS, Units};

use super::args::{DEFAULT_OMEGA, List, SpeedArgs, parse_phases, phases_for};
use super::grid::{check_writable_dir, interrupt_flag};
use super::{ParamArgs, SolveArgs, note_long_run, print_warnings, sig, warn_coarse_rk};

/// The operating point(s) and where to write.
#[derive(Args, Debug, Clone)]
#[command(next_help_heading = "Operating point")]
pub struct PointArgs {
    #[command(flatten)]
    pub speed: SpeedArgs,
    /// Phases phi_2,...,phi_n, one per intermediate shaft [that stage's mesh cycles] (default
    /// 0 for every shaft); repeat to overlay several phase sets
    #[arg(long, value_name = "PHI[,PHI..]", action = ArgAction::Append, value_parser = parse_phases, allow_hyphen_values = true)]
    pub phase: Vec<List>,
    /// Output directory (created if needed)
    #[arg(long, value_name = "DIR", help_heading = "Output")]
    pub out: PathBuf,
}

impl PointArgs {
    /// Every phase set given (one of zeros when none is), each checked against a train of
    /// `stages`.
    fn phase_sets(&self, stages: usize) -> anyhow::Result<Vec<Vec<f64>>> {
        if self.phase.is_empty() {
            return Ok(vec![phases_for(None, stages)?]);
        }
        self.phase
            .iter()
            .map(|l| phases_for(Some(&l.0), stages))
            .collect()
    }
}

#[derive(Args, Debug)]
pub struct SpectrumArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    #[command(flatten)]
    pub solve: SolveArgs,
    #[command(flatten)]
    pub point: PointArgs,
    /// Highest order of the stage-I mesh frequency shown in the plot
    #[arg(long, default_value_t = 4.0, help_heading = "Output")]
    pub max_order: f64,
}

#[derive(Args, Debug)]
pub struct ResponseArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    #[command(flatten)]
    pub solve: SolveArgs,
    #[command(flatten)]
    pub point: PointArgs,
    /// Stage-I mesh cycles of the steady state to write and plot (the last ones of the record)
    #[arg(long, default_value_t = 10, help_heading = "Output")]
    pub cycles: u32,
}

/// What [`solve_all`] hands on: the model, samples per cycle, Omega, the steady states, and
/// the lock on the output directory, held until the files are written.
type Solved = (Model, u32, f64, Vec<SteadyState>, OutputLock);

/// Steady states with their time series at every phase, in parallel, once the output
/// directory is this run's alone.
fn solve_all(params: &ParamArgs, solve: &SolveArgs, point: &PointArgs) -> anyhow::Result<Solved> {
    let model = Model::new(&params.params()?)?;
    let omega = point.speed.omega(&model, Some(DEFAULT_OMEGA))?;
    let mut settings = solve.settings()?;
    settings.keep_series = true;
    let phases: Vec<f64> = point
        .phase_sets(model.teeth.len())?
        .iter()
        .map(|set| set.first().copied().unwrap_or(0.0))
        .collect();
    for &p in &phases {
        OperatingPoint::new(omega, p).validate()?;
    }
    check_writable_dir(&point.out)?;
    // one run at a time in DIR, whichever command: a second would interleave its files
    let lock = OutputLock::acquire(
        &point.out.join(DIR_LOCK_FILE),
        &format!("output directory {}", point.out.display()),
        false,
    )?;
    print_warnings(&model.warnings);
    warn_coarse_rk(&model, &settings, omega);
    note_long_run(&model, &settings, omega, phases.len());
    // Ctrl-C while solving ends the command before anything is written; while writing, the
    // files are completed first (a second Ctrl-C exits at once)
    let cancel = interrupt_flag();
    let states = phases
        .par_iter()
        .map(|&p| steady_state(&model, OperatingPoint::new(omega, p), &settings).map(|o| o.state))
        .collect::<Result<Vec<_>, _>>()?;
    if cancel.is_cancelled() {
        anyhow::bail!("interrupted (nothing written)");
    }
    Ok((model, settings.samples_per_cycle, omega, states, lock))
}

pub fn run_spectrum(a: SpectrumArgs) -> anyhow::Result<()> {
    // orders above the Nyquist order (half the samples per cycle) carry no spectrum
    let nyquist = a.solve.samples_per_cycle as f64 / 2.0;
    if !(a.max_order.is_finite() && a.max_order > 0.0 && a.max_order <= nyquist) {
        anyhow::bail!(
            "invalid --max-order {}: must be a number > 0 and at most the Nyquist order {nyquist} \
             (half of --samples-per-cycle)",
            gearphase::numfmt::num(a.max_order)
        );
    }
    let (model, spc, omega, states, _lock) = solve_all(&a.params, &a.solve, &a.point)?;
    let run = Provenance::new(&model.params, &a.solve.settings()?);
    let units = Units::of(&model);
    // each phase's spectrum of each stage's mesh velocity
    let spectra: Vec<PerStage<Spectrum>> = states
        .iter()
        .map(|s| {
            let series = s.series.as_ref().expect("series kept");
            let mut an = SpectrumAnalyzer::new(series.samples.len());
            s.rms
                .map_stages(|stage, _| an.analyze(&series.mesh_velocity(stage), spc as f64))
        })
        .collect();
    let csv = a.point.out.join("spectrum.csv");
    gearphase::io::write_atomic(&csv, |w| {
        run.write_csv_comment(w)?;
        let stages: Vec<Stage> = model.teeth.stages().collect();
        let keys: Vec<String> = stages
            .iter()
            .map(|s| s.mesh_key("amplitude_", "_dot_nd"))
            .collect();
        writeln!(
            w,
            "omega_nd,{SPEED_COLUMNS},phi_cycles,order_stage1_mesh,{}",
            keys.join(",")
        )?;
        let speed = format!("{omega},{}", units.speed_columns(omega));
        for (s, sp) in states.iter().zip(&spectra) {
            for k in 0..sp[Stage::I].order.len() {
                write!(w, "{speed},{},{}", s.phase, sp[Stage::I].order[k])?;
                for spectrum in sp {
                    write!(w, ",{}", spectrum.amplitude[k])?;
                }
                writeln!(w)?;
            }
        }
        Ok(())
    })?;
    #[cfg_attr(not(feature = "plot"), allow(unused_mut))]
    let mut files = vec![csv];
    outln!(
        "spectrum at {}  (orders of the stage-I mesh frequency; stage II meshes at order {:.4})",
        units.speed_text(omega),
        model.mesh_ratio()
    );
    for (s, sp) in states.iter().zip(&spectra) {
        let top = top_peaks(&sp[Stage::I], 4);
        let list: Vec<String> = top
            .iter()
            .map(|(o, amp)| format!("{o:.3} ({amp:.4})"))
            .collect();
        outln!(
            "phi = {:<8} RMS u1' {}  largest lines of u1': {}",
            s.phase,
            sig(s.rms[Stage::I]),
            list.join(", ")
        );
    }
    #[cfg(feature = "plot")]
    {
        use gearphase::plot::{LinePlot, Series, SeriesStyle, save};
        let harmonics = mesh_harmonics(
            &model.mesh_frequency_ratios(),
            a.max_order.ceil() as u32 + 1,
        );
        let markers: Vec<(f64, String)> = harmonics
            .enumerate()
            .flat_map(|(stage, h)| h.iter().map(move |&o| (o, stage.roman().to_string())))
            .collect();
        for stage in model.teeth.stages() {
            let sig = stage.mesh_key("", "");
            let series = states
                .iter()
                .zip(&spectra)
                .enumerate()
                .map(|(k, (s, sp))| Series {
                    name: format!("phi = {}", s.phase),
                    points: sp[stage]
                        .order
                        .iter()
                        .zip(&sp[stage].amplitude)
                        .skip(1)
                        .filter(|(o, _)| **o <= a.max_order)
                        .map(|(o, v)| (*o, *v))
                        .collect(),
                    style: SeriesStyle::Line,
                    colour: k,
                })
                .collect();
            files.extend(save(
                &a.point.out.join(format!("spectrum_{sig}_dot")),
                &LinePlot {
                    title: format!(
                        "Hann-windowed spectrum of {sig}' at Omega = {} (grey: mesh harmonics of stages I and II)",
                        num(omega)
                    ),
                    x_label: "order of the stage-I mesh frequency".into(),
                    y_label: format!("amplitude of {sig}'"),
                    series,
                    markers: markers.clone(),
                    y_range: None,
                },
            )?);
        }
    }
    #[cfg(not(feature = "plot"))]
    let _ = mesh_harmonics;
    report_files(&files);
    Ok(())
}

/// The `n` largest local maxima above DC: `(order, amplitude)`, largest first.
fn top_peaks(s: &Spectrum, n: usize) -> Vec<(f64, f64)> {
    let a = &s.amplitude;
    let mut peaks: Vec<(f64, f64)> = (1..a.len().saturating_sub(1))
        .filter(|&k| a[k] > a[k - 1] && a[k] >= a[k + 1])
        .map(|k| (s.order[k], a[k]))
        .collect();
    peaks.sort_by(|x, y| y.1.total_cmp(&x.1));
    peaks.truncate(n);
    peaks
}

pub fn run_response(a: ResponseArgs) -> anyhow::Result<()> {
    if a.cycles == 0 {
        anyhow::bail!("invalid --cycles 0: must be at least 1 stage-I mesh cycle");
    }
    if a.cycles > a.solve.record_cycles {
        anyhow::bail!(
            "invalid --cycles {}: at most the recorded window (--record-cycles {})",
            a.cycles,
            a.solve.record_cycles
        );
    }
    let (model, spc, omega, states, _lock) = solve_all(&a.params, &a.solve, &a.point)?;
    let run = Provenance::new(&model.params, &a.solve.settings()?);
    let units = Units::of(&model);
    let keep = (a.cycles * spc) as usize;
    let tail = |s: &SteadyState| {
        let v = &s.series.as_ref().expect("series kept").samples;
        v[v.len().saturating_sub(keep)..].to_vec()
    };
    let csv = a.point.out.join("response.csv");
    gearphase::io::write_atomic(&csv, |w| {
        run.write_csv_comment(w)?;
        let stages: Vec<Stage> = model.teeth.stages().collect();
        let mut header = [
            "omega_nd",
            "input_rpm",
            "mesh_hz",
            "phi_cycles",
            "mesh_cycles",
            "tau_nd",
        ]
        .map(String::from)
        .to_vec();
        for s in &stages {
            header.push(s.mesh_key("", "_nd"));
            header.push(s.mesh_key("", "_dot_nd"));
        }
        writeln!(w, "{}", header.join(","))?;
        let speed = format!("{omega},{}", units.speed_columns(omega));
        for s in &states {
            for x in tail(s) {
                write!(w, "{speed},{},{},{}", s.phase, x.cycles, x.tau)?;
                for &stage in &stages {
                    write!(
                        w,
                        ",{},{}",
                        x.mesh_displacement(stage),
                        x.mesh_velocity(stage)
                    )?;
                }
                writeln!(w)?;
            }
        }
        Ok(())
    })?;
    #[cfg_attr(not(feature = "plot"), allow(unused_mut))]
    let mut files = vec![csv];
    outln!("time response at {}", units.speed_text(omega));
    for s in &states {
        let rms: Vec<String> = s
            .rms
            .enumerate()
            .map(|(stage, &v)| format!("RMS u{}' {}", stage.mesh_coordinate(), sig(v)))
            .collect();
        let impact: Vec<String> = s.impact.iter().map(|i| i.to_string()).collect();
        outln!(
            "phi = {:<8} {}  impact {}{}",
            s.phase,
            rms.join("  "),
            impact.join(" / "),
            if s.periodic { "" } else { "  (not periodic)" }
        );
    }
    #[cfg(feature = "plot")]
    {
        use gearphase::plot::{LinePlot, Series, SeriesStyle, save};
        for stage in model.teeth.stages() {
            let sig = stage.mesh_key("", "");
            let series = states
                .iter()
                .enumerate()
                .map(|(k, s)| Series {
                    name: format!("phi = {}", s.phase),
                    points: tail(s)
                        .iter()
                        .map(|x| (x.cycles, x.mesh_velocity(stage)))
                        .collect(),
                    style: SeriesStyle::Line,
                    colour: k,
                })
                .collect();
            files.extend(save(
                &a.point.out.join(format!("response_{sig}_dot")),
                &LinePlot {
                    title: format!("Steady-state {sig}' at Omega = {}", num(omega)),
                    x_label: "stage-I mesh cycles".into(),
                    y_label: format!("{sig}' (dimensionless velocity)"),
                    series,
                    markers: vec![],
                    y_range: None,
                },
            )?);
        }
    }
    report_files(&files);
    Ok(())
}

fn report_files(files: &[PathBuf]) {
    for f in files {
        errln!("wrote {}", Path::new(f).display());
    }
}
