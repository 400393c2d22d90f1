//! A rerun reproduces its row bit for bit and names a changed input; `check` validates a
//! campaign and prints its cost.

use super::*;

#[test]
fn a_rerun_reproduces_its_row_bit_for_bit_and_a_changed_input_is_named() {
    let d = setup("rerun", CAMPAIGN);
    let (c, o, e) = rlv_sim_in(
        &d,
        &["campaign", "campaign.ron", "--out", "res", "--runs", "4"],
    );
    assert_eq!(c, 0, "{o}{e}");
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "rerun", "res", "--run", "3"]);
    assert_eq!(c, 0, "{o}{e}");
    assert_eq!(o.matches("bit for bit").count(), 2, "{o}");
    assert!(d
        .join("res/rerun/realistic-proposed-run000003.parquet")
        .is_file());
    // Out of range, an unknown design, a changed scenario file.
    let (c, _, e) = rlv_sim_in(&d, &["campaign", "rerun", "res", "--run", "4"]);
    assert_eq!(c, 2);
    assert!(e.contains("runs 0 to 3"), "{e}");
    let (c, _, e) = rlv_sim_in(
        &d,
        &["campaign", "rerun", "res", "--run", "1", "--design", "pid"],
    );
    assert_eq!(c, 2);
    assert!(
        e.contains("realistic-proposed, realistic-smc-designed"),
        "{e}"
    );
    let text = std::fs::read_to_string(d.join("smc.ron")).unwrap();
    std::fs::write(
        d.join("smc.ron"),
        text.replace("duration_s: 1.0", "duration_s: 1.5"),
    )
    .unwrap();
    let (c, _, e) = rlv_sim_in(&d, &["campaign", "rerun", "res", "--run", "1"]);
    assert_eq!(c, 2);
    assert!(
        e.contains("smc.ron") && e.contains("has changed since the campaign ran"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn check_validates_a_campaign_and_prints_its_cost() {
    let d = setup("check", CAMPAIGN);
    let (c, o, e) = rlv_sim_in(&d, &["check", "campaign.ron"]);
    assert_eq!(c, 0, "{o}{e}");
    assert!(o.contains("valid campaign `test`: 6 runs"), "{o}");
    assert!(
        o.contains("dispersion `dw`: disturbances.d_w_amplitude_ftlbf ~ TruncatedNormal"),
        "{o}"
    );
    assert!(o.contains("12 simulations"), "{o}");
    let _ = std::fs::remove_dir_all(&d);
}
