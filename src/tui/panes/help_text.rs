//! The words of the help pages: what each pane shows and the idea behind it (docs/model.md
//! has the formulas). Where a page quotes the screen (a title, a glyph, a legend) it is built
//! from the constants and functions that draw it, so the quote cannot drift. Every line fits
//! the 76 columns of the popup at 80x24, every page its 21 rows.

use crate::measure::PhaseWorth;
use crate::orbit::continuation::BifurcationKind;
use crate::tui::results::{SWEEP_PASSES, SWEEP_TOLERANCE};
use crate::tui::study::{MAP_OMEGAS, MAP_PHASES};

use super::{branch, map, phasing, rms, spectrum, status, stiffness};

/// The lines of a page, owned (some are built).
pub type Text = Vec<String>;

fn own(lines: &[&str]) -> Text {
    lines.iter().map(|l| l.to_string()).collect()
}

pub fn params() -> Text {
    own(&[
        "The gear train: gear 1 drives gear 2 (stage I); gears 2 and 3 turn together",
        "on the intermediate shaft; gear 3 drives gear 4 (stage II). Up/Down select",
        "a row, Left/Right step it (Shift: x10), Enter types a value.",
        " z1..z4      teeth; z2 and z3 set the phasing (see Theory)",
        " phase phi   stage II's mesh cycle when stage I's begins, in stage-II",
        "             cycles: at stage-I cycle c, stage II is at frac(z3/z2 c + phi).",
        "             Turning gear 3 on the shaft by theta adds z3 theta / 2 pi.",
        "             Phases g/z2 apart are the same system: reduced to [0, g/z2).",
        " Omega       stage-I mesh frequency over wn/2pi, wn = sqrt(kbar1/me1): the",
        "             line below gives input rpm and mesh Hz; Enter takes any of",
        "             0.8, 43000rpm, 8600hz, 8.6khz.",
        " map Omega   the map's range: auto follows Omega; type lo-hi to fix it",
        " module, face width, load Tout: the gears' size and the torque on gear 4",
        " backlash b  half backlash of every stage [mm]: the unit of u1, u3",
        " zeta        damping ratios of the meshes and of the shaft",
        " stiffness   how the single-pair mesh stiffness k_t is computed",
        " steady      how status, sweep and map find a steady state (auto: the",
        "             shot orbit where stable and reached by marching, else march)",
        "A new gear set's model is built in the background (the pane says so). A",
        "refused value stays in its box: type anew, Backspace fixes it, Esc cancels.",
    ])
}

pub const THEORY: &[&str] = &[
    "Numbers of the gear set, known before any simulation.",
    " contact ratio  eps, the mean number of tooth pairs in contact. For",
    "                1 < eps < 2 two pairs carry the load for a share eps - 1",
    "                of each mesh cycle, one pair for the rest: the mesh",
    "                stiffness is a rectangular wave (Phasing diagram).",
    " gcd(z2, z3)    g. One stage-I mesh cycle moves stage II on by z3/z2 of",
    "                its cycles, so phi, phi + z3/z2, phi + 2 z3/z2 ... (mod 1)",
    "                are the same system: the distinct phases fill [0, g/z2).",
    " phasing range  g/z2 stage-II cycles; as an angle of gear 3 against",
    "                gear 2, 360/lcm(z2, z3) degrees.",
    " system period  z2/g stage-I cycles: then both meshes are back where they",
    "                started; a periodic response repeats after it (or after",
    "                a multiple: period doubling).",
    " coprime        g = 1: a tiny range and a long period, the phase matters",
    "                little. A large g: a wide range, the phase matters.",
    " w_k / w_n      natural frequencies of the linearised 3-DOF model",
    " resonances     Omega = (w_k/wn)/(h r), r = 1 for stage I, z3/z2 for",
    "                stage II, h = 1: linear; with impacts peaks bend lower.",
    " warnings       the geometry checks that failed: key w shows them.",
];

pub fn time() -> Text {
    let mut t = own(&[
        "The live simulation at the current (Omega, phi), against time in stage-I",
        "mesh cycles (the last 8; [ and ] show fewer or more).",
        " u1'  stage I and u3' stage II: velocities of the dynamic transmission",
        "      errors, du/dtau, dimensionless (u = x/b1, tau = wn t).",
        " u1, u3 (key u): the transmission errors in half backlashes: in contact",
        "      while u - e > 1, apart (in the backlash) while |u - e| <= 1, the",
        "      back flanks touch when u - e < -1.",
    ]);
    t.extend(own(&[
        "Each run starts from the static equilibrium: a transient (the title says",
        "\"transient n/N\"), then a record of whole system periods, measured for",
        "the spectrum; then it runs on. The status bar's verdict and RMS are the",
        "library's steady state (key s: auto, march or shoot), the answer",
        "`gearphase simulate` prints.",
        "The RMS is taken about the mean: sqrt(mean(v^2) - mean(v)^2).",
        " p pauses, r restarts from the equilibrium.",
        "Without colour u1' is drawn with braille dots, u3' with bold dots.",
    ]));
    t
}

pub fn stiffness() -> Text {
    let [(curve_glyph, curve), (wave_glyph, wave)] = stiffness::LEGEND;
    vec![
        "Key K shows it in the phasing diagram's place (K again: the diagram).".into(),
        "The mesh stiffness of stage I (top) and stage II (below) in N/m against".into(),
        "time in stage-I mesh cycles, over the diagram's window (+ / -) at phi.".into(),
        format!(" {curve_glyph} {curve}: the method's curve (Parameters: stiffness), the"),
        "            sum of the single-pair stiffness of the pairs in contact; it".into(),
        "            steps where a pair enters or leaves and bends in between as".into(),
        "            the contact moves along the teeth (iso6336: no bend).".into(),
        format!(" {wave_glyph} {wave}: the n k_t / (n+1) k_t wave the dynamics use"),
        "            by default (--tvms rect), k_t the curve's single-pair".into(),
        "            mean, so wave and curve have the same mean eps k_t.".into(),
        "With --tvms curve (a preset's tvms key) the dynamics use the curve.".into(),
        "The curves are sampled in the background when the view changes.".into(),
    ]
}

pub fn harmonics() -> Text {
    vec![
        "Key f shows it in the phasing diagram's place (f again: the diagram).".into(),
        "Each stage's stiffness wave k(s)/kbar, s its mesh cycle, is a sum of".into(),
        "harmonics h: the lines give each one's order (in stage-I mesh orders:".into(),
        "h for stage I, h z3/z2 for stage II), amplitude and phase; phi turns".into(),
        "stage II's harmonic h by h x 360 x phi degrees.".into(),
        "In the linear picture, at the static deflection, the mesh forces".into(),
        "fluctuate as (kappa_j - 1) F_j, and on the intermediate shaft they act".into(),
        "against each other: the shaft torque is (kappa_1 - 1) - (kappa_2 - 1) of".into(),
        "the static torque. Harmonics of equal frequency add as phasors: stage I's".into(),
        "h meets stage II's m where h z2 = m z3. The circle draws the lowest".into(),
        "meeting: I from the centre, minus II from its tip, R the resultant. A".into(),
        "phase that turns II onto I shortens R: the excitations cancel there.".into(),
        "The chart: the shaft torque's RMS over the phasing range (all meeting".into(),
        "harmonics) beside the simulated RMS of the followed stage (v), each on".into(),
        "its own scale, optima marked. Where they differ, the dynamics (modes".into(),
        "near the mesh orders) or contact loss (n: the linear model) decide.".into(),
        "Coprime sets meet only at high harmonics: the picture is flat there.".into(),
        "docs/teaching.md derives it.".into(),
    ]
}

pub fn gears() -> Text {
    vec![
        "Key g shows it in the phasing diagram's place (g again: the diagram).".into(),
        "Gears 2 and 3 on the intermediate shaft, seen along it, a mark per".into(),
        "tooth, the reference tooth long. Gear 3 is turned against gear 2 by".into(),
        "theta = 360 phi / z3 degrees: phi tooth pitches of gear 3, since one".into(),
        "stage-II mesh cycle is one tooth of gear 3. The short line above each".into(),
        "disc is the shaft's reference (0 degrees).".into(),
        "Turning by 360 / lcm(z2, z3) degrees gives the same system again (the".into(),
        "line under the discs says it): the phasing range g/z2 in phi.".into(),
        "It follows phi as you change it (Parameters: phi, o, a click on the".into(),
        "RMS curve). The same instruction: gearphase design, column gear3_angle.".into(),
    ]
}

pub fn phasing() -> Text {
    let (phi, ahead) = phasing::title_words(0.1, 0.5, 0.2);
    let glyph = |d| {
        phasing::state_style(
            &crate::tui::theme::Theme::new(crate::tui::theme::ColorMode::Mono),
            d,
        )
        .0
    };
    let (both, one, two, none) = (
        glyph([true, true]),
        glyph([true, false]),
        glyph([false, true]),
        glyph([false, false]),
    );
    vec![
        "The mesh stiffness of both stages against time in stage-I mesh cycles.".into(),
        " k1 (top)     stage I: high while n+1 tooth pairs are in contact (the".into(),
        "              first eps1 - n of each cycle, n = floor(eps1)), low with n.".into(),
        " k2 (below)   stage II: z3/z2 times as fast, and moved by phi.".into(),
        format!("Title \"{phi}: {ahead}\":"),
        "  phi out of its range g/z2, then the shift phi z2/z3 that phi gives".into(),
        "  stage II's wave, in stage-I cycles (ahead of phi = 0). Both waves".into(),
        "  repeat after the system period, z2/g stage-I cycles; the axis says".into(),
        "  which cycles are shown.".into(),
        "Strip: the pairs in contact in stage I + stage II at each instant:".into(),
        format!("  {both} both stages high (2+2 for 1 < eps < 2)   {one} stage I high only (2+1)"),
        format!("  {two} stage II high only (1+2)                 {none} both low (1+1)"),
        "  The top half of a cell is stage I, the bottom half stage II.".into(),
        "Each edge changes the stiffness and so excites the gears; phi moves the".into(),
        "edges of stage II against those of stage I, which is why it changes".into(),
        "the vibration. The optimal phase puts them where they excite least.".into(),
        " + / -  show fewer / more cycles (a coprime set has a long period)".into(),
    ]
}

pub fn spectrum() -> Text {
    let [m1, m2] = spectrum::MARKS;
    vec![
        "Amplitude spectrum of u1' and u3' over the last record (Hann window, log".into(),
        "scale, 4 decades), against frequency in orders of the stage-I mesh".into(),
        "frequency: order 1 is f_m1.".into(),
        format!(" {m1}   stage I's mesh harmonics, at orders 1, 2, 3 ..."),
        format!(" {m2}   stage II's, at orders z3/z2, 2 z3/z2 ..."),
        "A periodic response has lines only at multiples of g/z2 (one system".into(),
        "period); lines between them (half the lowest, ...) mean a period-doubled".into(),
        "or longer response; a broad smear means it is not periodic.".into(),
        "Without colour u1' is drawn with braille dots, u3' with bold dots.".into(),
    ]
}

pub fn rms() -> Text {
    let [coarse, full] = SWEEP_PASSES;
    let example = PhaseWorth {
        worst_phase: 0.0104,
        best_phase: 0.25,
        rms_max: 0.4201,
        rms_min: 0.4143,
        rms_mean: 0.4172,
        reduction_percent: 100.0 * (0.4201 - 0.4143) / 0.4201,
        no_effect: false,
        tolerance: SWEEP_TOLERANCE * 0.4172,
        optimal: Vec::new(),
    };
    vec![
        format!("The phase sweep: the steady-state RMS of u1' and u3' at {full} phases over"),
        format!("the whole phasing range [0, g/z2) at the current Omega (a quick pass of"),
        format!("{coarse} first). Each curve is drawn on its own scale, its minimum at the"),
        format!(
            "bottom, its maximum at the top (at least {:.0} % of its mean apart), so a",
            100.0 * SWEEP_TOLERANCE
        ),
        "change of 1 % shows; the y axis gives the followed quantity's (v) RMS.".into(),
        "The vertical line is your phi; a point pinned as A (key a) is dotted.".into(),
        "The optimal-phase rule (docs/model.md section 7): a minimum of the".into(),
        "circular curve is an optimal phase when it lies deeper than the".into(),
        "tolerance, 1 % of the mean RMS over phi, below the maxima on both sides;".into(),
        "its phase is refined by a parabola through three points. When max - min".into(),
        "is below the tolerance the phase has no effect at this Omega.".into(),
        format!("Below the curve, e.g.{}:", rms::worth_text(&example)),
        " worst        the phase of the largest RMS".into(),
        " max -> min   the RMS at the worst and the best phase (then in m/s)".into(),
        " -n %         the reduction (max - min)/max: what the best phase saves".into(),
        "              against the worst (also on the status bar)".into(),
        " v            switch the quantity (u1' stage I / u3' stage II) that o,".into(),
        "              the status bar and the map follow (marked >)".into(),
        " o            go to the next optimal phase of that quantity".into(),
        " click        go to that phase".into(),
    ]
}

pub fn map() -> Text {
    let keys = map::MARK_KEYS;
    vec![
        "RMS of u1' (or u3', key v) over Omega (across, the map Omega row's range)".into(),
        format!("and phi (up, the whole phasing range): {MAP_OMEGAS} x {MAP_PHASES} steady"),
        "states, computed after the phase sweep. A denser character, or a warmer".into(),
        "colour, is a larger RMS; the legend runs from the smallest RMS of the map".into(),
        "to the largest (in m/s beside it).".into(),
        format!(
            "{}  an optimal phase of its Omega column: the ridge of optima",
            keys[0]
        ),
        format!(
            "{}      your operating point; the map moves to keep it in (auto)",
            keys[1]
        ),
        format!(
            "{}  a linear primary resonance (Theory) on the Omega axis",
            keys[2]
        ),
        format!(
            " {}  a steady state that is not periodic (not settled, or quasi-periodic):",
            map::UNSTEADY
        ),
        "    its RMS is an average over the record window, not an orbit's".into(),
        format!(
            "Without colour the ramp is '{}', low to high.",
            crate::tui::theme::RAMP_ASCII.iter().collect::<String>()
        ),
        "Click a cell to go to that (Omega, phi); b shows the branch view here.".into(),
        "A map over the library's time or memory budget is refused, saying why.".into(),
    ]
}

pub fn branch() -> Text {
    let g = branch::glyph;
    vec![
        "Periodic orbits followed over Omega at your phi (continuation): the RMS".into(),
        "u1' of each orbit against Omega, around your Omega.".into(),
        " solid      stable orbits: what a simulation settles on".into(),
        format!(
            " {}          unstable orbits: they exist but a simulation leaves them",
            branch::UNSTABLE
        ),
        format!(
            " {} fold     the branch turns back: a jump between two stable orbits",
            g(BifurcationKind::Fold)
        ),
        format!(
            " {} PD       period doubling: a period-2 branch starts (followed too)",
            g(BifurcationKind::PeriodDoubling)
        ),
        format!(
            " {} NS       Neimark-Sacker: the orbit gives way to a quasi-periodic one",
            g(BifurcationKind::NeimarkSacker)
        ),
        format!(
            " {} grazing  a tooth pair starts to lose contact",
            g(BifurcationKind::Grazing)
        ),
        format!(" {}          your Omega", branch::CURSOR),
        "The status bar names the orbit at your Omega once every branch is in:".into(),
        "its period in system periods and whether it is stable.".into(),
    ]
}

pub fn status() -> Text {
    vec![
        "Line 1, left to right (shortened to fit the width):".into(),
        format!(
            " {} /{}    the live simulation runs or is paused (p)",
            status::LIVE[0].trim(),
            status::LIVE[1]
        ),
        format!(
            " verdict          the library's steady state here ({} until",
            status::SETTLING
        ),
        "                  known): periodic, not settled, or not periodic".into(),
        " impact I / II    none: teeth always in contact; single-sided: they".into(),
        "                  part; double-sided: the back flanks hit too".into(),
        " best phi ...     the optimal phase's worth for the quantity of v".into(),
        " RMS a/b          RMS of u1' / u3' of that steady state (and m/s)".into(),
        " orbit            the periodic orbit at this Omega (branch view)".into(),
        " sim ...          the live run: transient, recording, cycle".into(),
        " steady ...       how status, sweep and map find steady states (s)".into(),
        " sweep / map      progress of the phase sweep and the map".into(),
        "Line 2: the last message (refusals in red, notes such as a reduced phase".into(),
        "or a map that moved), wrapped whole; otherwise the key hints.".into(),
    ]
}
