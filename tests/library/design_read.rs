//! `design::output::read_designs`: a `designs.csv` written by a library search on a tiny case
//! reads back to the rows the library wrote, to the bit, a failed set's quoted message included.

use crate::design_support::tiny_search;

use gearphase::design::SetResult;
use gearphase::design::output::{all_rows, read_designs, write_designs_csv};

#[test]
fn designs_csv_reads_back_to_the_rows_written() {
    let (search, enumeration, mut outcomes) = tiny_search();
    assert_eq!(outcomes.len(), 13);
    // a failed set whose message needs quoting (a comma, a quote, a line break)
    outcomes[3].result = SetResult::Failed {
        error: "refused, \"for a test\"\nsecond line".into(),
    };
    let dir = std::env::temp_dir().join(format!("gearphase-design-read-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut file = std::fs::File::create(dir.join("designs.csv")).unwrap();
    write_designs_csv(&mut file, &search, &enumeration, &outcomes).unwrap();
    drop(file);

    let read = read_designs(&dir).unwrap();
    let want = all_rows(&search, &enumeration, &outcomes);
    assert_eq!(read.path, dir.join("designs.csv"));
    assert_eq!(read.rows.len(), want.len());
    for (r, w) in read.rows.iter().zip(&want) {
        assert_eq!(r.rank, w.rank);
        assert_eq!(r.teeth, w.teeth);
        assert_eq!(r.ratio.to_bits(), w.ratio.to_bits());
        assert_eq!(r.gcd, w.gcd);
        assert_eq!(
            r.phase_range_cycles.to_bits(),
            w.phase_range_cycles.to_bits()
        );
        assert_eq!(r.status, w.status);
        match (&r.ranked, &w.result) {
            (None, None) => assert!(r.status.starts_with("failed: ")),
            (Some(r), Some(w)) => {
                let bits = [
                    (r.best_phase_cycles, w.best_phase_cycles),
                    (r.gear3_angle_deg, w.assembly.gear3_degrees),
                    (r.objective_m_per_s, w.objective_m_per_s),
                    (r.objective_from_rest_m_per_s, w.objective_from_rest_m_per_s),
                    (r.objective_worst_m_per_s, w.objective_worst_m_per_s),
                    (r.reduction_percent, w.reduction_percent),
                    (
                        r.reduction_within_tol_percent,
                        w.reduction_within_tol_percent,
                    ),
                ];
                for (a, b) in bits {
                    assert_eq!(a.to_bits(), b.to_bits());
                }
                assert_eq!(r.coexisting, "not-assessed");
                assert_eq!(r.not_settled_at_best, w.not_settled_at_best);
                assert_eq!(r.not_periodic_at_best, w.not_periodic_at_best);
            }
            _ => panic!("rank and result disagree for {:?}", r.teeth),
        }
    }
    let failed = read.rows.last().unwrap();
    assert_eq!(failed.rank, None);
    assert_eq!(
        failed.status,
        "failed: refused, \"for a test\"\nsecond line"
    );
    // best first: the ranked objective never falls down the list
    let objectives: Vec<f64> = read
        .rows
        .iter()
        .filter_map(|r| r.ranked.as_ref().map(|x| x.objective_m_per_s))
        .collect();
    assert!(
        objectives.windows(2).all(|w| w[0] <= w[1]),
        "{objectives:?}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_missing_or_foreign_file_is_refused_with_its_path() {
    let dir = std::env::temp_dir().join(format!("gearphase-design-none-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let e = read_designs(&dir).unwrap_err().to_string();
    assert!(e.contains("designs.csv"), "{e}");
    std::fs::write(dir.join("designs.csv"), "omega,phi\n0.8,0\n").unwrap();
    let e = read_designs(&dir).unwrap_err().to_string();
    assert!(e.contains("no column 'rank'"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
