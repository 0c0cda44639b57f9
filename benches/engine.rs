//! Inner pieces of the exact engine: the substep exponential, one period of propagation, the
//! power series used after a crossing, an advance by the ladder, and the location of a crossing.
//! `cargo bench`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

use gearphase::model::Contact;
use gearphase::solve::exact::crossing::{Ends, first_exit};
use gearphase::solve::exact::expm::{Series, expm, expm_with_integrals};
use gearphase::solve::exact::ladder::Ladder;
use gearphase::solve::exact::system::{Lti, PLAIN, level_index, state_index};
use gearphase::solve::{ExactEngine, Propagator, Simulation};
use gearphase::{GearTrainParams, Model, OperatingPoint, SolveSettings};

fn model(preset: &str) -> Model {
    Model::new(&GearTrainParams::load(preset).unwrap()).unwrap()
}

fn pieces(c: &mut Criterion) {
    let m = model("ratio1");
    let lti = Lti::<PLAIN>::new(&m, 0.8);
    let a = lti.a[state_index(level_index([1, 0], 2), [Contact::Drive, Contact::Drive])];
    let h = 0.9 / lti.rho;
    c.bench_function("expm 7x7 (substep cache fill)", |b| {
        b.iter(|| expm(black_box(&a), black_box(h)))
    });
    c.bench_function("expm + Van Loan RMS integrals 7x7", |b| {
        b.iter(|| expm_with_integrals(black_box(&a), black_box(h), [3, 5]))
    });
    let e = expm(&a, h);
    let y = m.static_state();
    let z = lti.augment(&y, [0.0, 0.0]);
    c.bench_function("cached substep z <- E z (7x7 mat-vec)", |b| {
        b.iter(|| black_box(&e) * black_box(z))
    });
    c.bench_function("power series from z (22 terms) and evaluation", |b| {
        b.iter(|| Series::new(black_box(&a), black_box(&z)).at(black_box(0.5 * h)))
    });
    let fast = &lti.fast[state_index(level_index([1, 0], 2), [Contact::Drive, Contact::Drive])];
    let mut buf = Series::empty();
    c.bench_function(
        "structured power series over one substep (as after a crossing)",
        |b| {
            b.iter(|| {
                buf.fill(black_box(fast), black_box(&z), black_box(h));
                buf.at(black_box(h))
            })
        },
    );
    // an advance of arbitrary length, as to a crossing or from it: the series alone, and the
    // nearest rung of the state's ladder with the series over the rest (0.37 h: mid-rung)
    c.bench_function("advance 0.37 h, series alone", |b| {
        b.iter(|| Series::advance(black_box(fast), black_box(&z), black_box(0.37 * h)))
    });
    let ladder = Ladder::new(&a, 1.0 / lti.rho);
    c.bench_function("advance 0.37 h, ladder rung and series", |b| {
        b.iter(|| ladder.advance(black_box(fast), black_box(&z), black_box(0.37 * h)))
    });
    // a crossing: separation from drive contact on a step where the gap falls through b1
    let zc = {
        let mut w = z;
        w[0] = m.beta[0] + 0.05;
        w[3] = -0.3;
        w
    };
    let sr = Series::new(&a, &zc);
    let mut p = sr.project(&lti.gap[0]);
    p.c[0] -= m.beta[0];
    let (ha, dha, _) = p.eval(0.0);
    let (hb, dhb, _) = p.eval(h);
    let ends = Ends {
        ha,
        dha,
        hb,
        dhb,
        len: h,
    };
    c.bench_function("crossing location on the exact series", |b| {
        b.iter(|| first_exit(black_box(&p), black_box(&ends)))
    });
}

fn propagation(c: &mut Criterion) {
    for preset in ["ratio1", "ratio2"] {
        let m = model(preset);
        let st = SolveSettings::default();
        let op = OperatingPoint::new(0.8, 0.0);
        let mut sim = Simulation::new(&m, op, &st).unwrap();
        let mut eng = ExactEngine::<PLAIN>::new(&m, 0.8, 0.0, &st);
        eng.run(&mut sim.state, 300.0, None).unwrap();
        let mut state = sim.state;
        let start = state;
        c.bench_function(
            &format!("{preset}: 10 steady-state cycles, no observer"),
            |b| {
                b.iter(|| {
                    state = start;
                    eng.run(&mut state, start.c + 10.0, None).unwrap();
                    black_box(state.y)
                })
            },
        );
    }
}

criterion_group!(benches, pieces, propagation);
criterion_main!(benches);
