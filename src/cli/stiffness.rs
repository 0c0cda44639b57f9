//! `gearphase stiffness`: the single-pair and mesh stiffness curves of a gear set's stages,
//! or of a bare pair.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use gearphase::Model;
use gearphase::gear::MeshGeometry;
use gearphase::params::ContactRatioMode;
use gearphase::stage::Stage;
use gearphase::stiffness::{
    PairSpec, StiffnessCurve, StiffnessMethod, default_bore_diameter, iso6336_single_stiffness,
};

use super::args::parse_list;
use super::{Choice, ParamArgs, print_json, print_warnings, sig};

#[derive(Args, Debug)]
pub struct StiffnessArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    /// Only this stage (1 or 2); default both
    #[arg(long, value_parser = clap::value_parser!(u8).range(1..=2))]
    pub stage: Option<u8>,
    /// Stiffness method (overrides --stiffness)
    #[arg(long, value_parser = Choice::<StiffnessMethod>::new())]
    pub method: Option<StiffnessMethod>,
    /// A bare pair ZA,ZB (gear A drives) instead of the gear set's stages; module, face
    /// width, material and --bore-mm (one value or DA,DB) from the other flags
    #[arg(long, value_name = "ZA,ZB", value_parser = parse_list)]
    pub pair: Option<super::args::List>,
    /// Print the curves as CSV (stage, curve, position, k)
    #[arg(long, conflicts_with = "json")]
    pub csv: bool,
    /// Print JSON
    #[arg(long)]
    pub json: bool,
    /// Draw the curves to FILE (.png or .svg)
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
}

/// The JSON read-out.
#[derive(Debug, Serialize)]
struct Readout {
    method: String,
    stages: Vec<StiffnessCurve>,
}

pub fn run(a: StiffnessArgs) -> anyhow::Result<()> {
    super::files::check_outputs(
        &a.params.preset_file(),
        &super::files::given(&[("--plot", &a.plot)]),
    )?;
    // a bare pair's --bore-mm has one or two values, read by `bare_pair`
    let mut train_args = a.params.clone();
    if a.pair.is_some() {
        train_args.bore_mm = None;
    }
    let mut params = train_args.params()?;
    if let Some(m) = a.method {
        params.stiffness = m;
        params.kt = None;
    }
    let method = params.stiffness;
    let (specs, given, warnings) = match &a.pair {
        Some(pair) => {
            let spec = bare_pair(&a, &params, &pair.0)?;
            method.check_domain(&spec)?;
            let w = method.warnings(&spec);
            let given = params.kt.as_ref().map(|k| *k.first()).into_iter().collect();
            (vec![spec], given, w)
        }
        None => {
            let model = Model::new(&params)?;
            print_warnings(&model.warnings);
            let stages: Vec<Stage> = match a.stage {
                Some(s) => Stage::numbered(s as usize).into_iter().collect(),
                None => model.teeth.stages().collect(),
            };
            let specs = stages.iter().map(|&s| model.pair_spec(s)).collect();
            let given: Vec<f64> = params
                .kt
                .map(|k| stages.iter().map(|&s| k[s]).collect())
                .unwrap_or_default();
            (specs, given, Vec::new())
        }
    };
    for w in &warnings {
        errln!("warning: {w}");
    }
    let stages: Vec<StiffnessCurve> = specs
        .iter()
        .enumerate()
        .map(|(i, spec)| match given.get(i) {
            Some(&k) => StiffnessCurve::given(k, spec),
            None => StiffnessCurve::new(method, spec),
        })
        .collect();
    for c in stages.iter().filter(|c| c.clamped) {
        errln!(
            "warning: z = {}/{}: part of the path of contact lies off the valid involute \
             (interference); the contact is held at the involute's end there",
            c.teeth[0],
            c.teeth[1]
        );
    }
    let method = if given.is_empty() {
        method.to_string()
    } else {
        "given".to_string()
    };
    #[cfg(feature = "plot")]
    if let Some(path) = &a.plot {
        gearphase::plot::save_as(path, &figure(&method, &stages))?;
        errln!("wrote {}", path.display());
    }
    #[cfg(not(feature = "plot"))]
    if a.plot.is_some() {
        anyhow::bail!("--plot needs the `plot` feature (built without it)");
    }
    if a.json {
        return print_json(&Readout { method, stages });
    }
    if a.csv {
        out!("{}", csv(&stages));
        return Ok(());
    }
    out!("{}", render(&method, &specs, &stages));
    Ok(())
}

/// The bare pair `--pair ZA,ZB` from the flags (teeth, module, width, material, bores).
fn bare_pair(
    a: &StiffnessArgs,
    p: &gearphase::GearTrainParams,
    pair: &[f64],
) -> anyhow::Result<PairSpec> {
    let teeth: [u32; 2] = match pair {
        [za, zb]
            if [za, zb]
                .iter()
                .all(|z| z.fract() == 0.0 && (5.0..=10_000.0).contains(*z)) =>
        {
            [*za as u32, *zb as u32]
        }
        _ => anyhow::bail!(
            "invalid --pair: give two whole tooth counts ZA,ZB from 5 to 10000 (gear A drives)"
        ),
    };
    // bores and contact ratio follow from the gears
    let mut spec = gearphase::model::pair_of(p, teeth, [0.0; 2], 0.0);
    let gears = spec.gears();
    spec.bore_diameter = match a.params.bore_mm.as_ref().map(|l| l.0.as_slice()) {
        None => gears.map(|g| default_bore_diameter(g.root_radius)),
        Some([d]) => [d * 1e-3; 2],
        Some([da, db]) => [da * 1e-3, db * 1e-3],
        Some(_) => anyhow::bail!("invalid --bore-mm: give one value for both gears or DA,DB"),
    };
    let mesh = MeshGeometry::new(gears[0], gears[1], spec.module, spec.alpha0);
    spec.contact_ratio = match p.contact_ratio {
        ContactRatioMode::Paper => mesh.contact_ratio(),
        ContactRatioMode::Capped => mesh.capped_contact_ratio(),
    };
    if spec.contact_ratio.is_nan() || spec.contact_ratio <= 1.0 {
        anyhow::bail!(
            "invalid --pair {}/{}: contact ratio {:.4} <= 1 (allowed: contact ratio > 1)",
            teeth[0],
            teeth[1],
            spec.contact_ratio
        );
    }
    spec.check(1)?;
    Ok(spec)
}

/// The readable summary, with ISO 6336's single stiffness for scale.
fn render(method: &str, specs: &[PairSpec], stages: &[StiffnessCurve]) -> String {
    let mut s = format!("mesh stiffness ({method})\n");
    for (spec, c) in specs.iter().zip(stages) {
        let iso =
            iso6336_single_stiffness(spec.teeth[0], spec.teeth[1], spec.face_width, spec.alpha0);
        let _ = writeln!(
            s,
            "  z = {}/{}  contact ratio {:.4}\n    single pair mean {} N/m ({:.3} x ISO 6336 {} N/m)\n    \
             mesh curve max {} min {} mean {} N/m\n    rectangular wave {} / {} N/m",
            c.teeth[0],
            c.teeth[1],
            c.contact_ratio,
            sig(c.k_single_mean),
            c.k_single_mean / iso,
            sig(iso),
            sig(c.k_mesh_max),
            sig(c.k_mesh_min),
            sig(c.k_mesh_mean),
            sig(c.rect_levels[0]),
            sig(c.rect_levels[1])
        );
    }
    s
}

/// CSV: the mesh curve over a cycle and the single-pair curve over its contact.
fn csv(stages: &[StiffnessCurve]) -> String {
    let mut s = String::from("pair,curve,position_cycles,k_n_per_m\n");
    for c in stages {
        let name = format!("{}/{}", c.teeth[0], c.teeth[1]);
        for (kind, pts) in [("mesh", &c.curve), ("single", &c.single)] {
            for p in pts.iter() {
                let _ = writeln!(s, "{name},{kind},{},{}", p[0], p[1]);
            }
        }
    }
    s
}

#[cfg(feature = "plot")]
fn figure(method: &str, stages: &[StiffnessCurve]) -> gearphase::plot::LinePlot {
    use gearphase::plot::{LinePlot, Series, SeriesStyle};
    let mut series = Vec::new();
    for (i, c) in stages.iter().enumerate() {
        let name = format!("({}) {}/{}", i + 1, c.teeth[0], c.teeth[1]);
        let pts = |v: &[[f64; 2]]| v.iter().map(|p| (p[0], p[1])).collect();
        series.push(Series {
            name: format!("{name} mesh k(s)"),
            points: pts(&c.curve),
            style: SeriesStyle::Line,
            colour: 2 * i,
        });
        series.push(Series {
            name: format!("{name} single pair k(u)"),
            points: pts(&c.single),
            style: SeriesStyle::Dashed,
            colour: 2 * i + 1,
        });
    }
    LinePlot {
        title: format!("Mesh stiffness ({method})"),
        x_label: "mesh cycles s (single pair: base pitches since contact began)".into(),
        y_label: "stiffness [N/m]".into(),
        series,
        markers: Vec::new(),
        y_range: None,
    }
}
