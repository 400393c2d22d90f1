//! Which failure happened is a variant with its data, not a sentence to search: a campaign's
//! mistakes, the runs, shards and threads asked for, and results folders that are not one.

use std::path::{Path, PathBuf};

use rlv_campaign::error::{PatternHint, ResultsProblem, SelectionError, SpecProblem};
use rlv_campaign::{merge, read_manifest, run_campaign, CampaignError, Options, Prepared, Shard};

use crate::common::root;

/// A fresh folder under the system's temporary directory.
fn folder(tag: &str) -> PathBuf {
    crate::common::folder("errors", tag)
}

/// A campaign of the paper's scenario with `dispersions` and `requirements` as written.
fn campaign(dir: &Path, runs: &str, dispersions: &str, requirements: &str) -> PathBuf {
    let scenario = root().join("scenarios/paper.ron");
    let text = format!(
        r#"Campaign(
    name: "errors",
    scenarios: ["{}"],
    runs: {runs},
    seed: 1,
    dispersions: [{dispersions}],
    requirements: [{requirements}],
)"#,
        scenario.display()
    );
    let path = dir.join("campaign.ron");
    std::fs::write(&path, text).unwrap();
    path
}

const BETA: &str =
    r#"(name: "beta0", path: "initial.beta_deg", distribution: Uniform(low: 20.0, high: 35.0))"#;

fn invalid(e: CampaignError) -> (String, SpecProblem) {
    match e {
        CampaignError::Invalid { field, problem, .. } => (field, *problem),
        other => panic!("not an invalid field: {other}"),
    }
}

#[test]
fn campaign_mistakes_are_variants_with_the_field() {
    let d = folder("spec");
    let load = |dispersions: &str, requirements: &str| {
        Prepared::load(&campaign(&d, "4", dispersions, requirements)).unwrap_err()
    };
    let (field, problem) = invalid(load("", ""));
    assert_eq!(
        (field.as_str(), problem),
        ("dispersions", SpecProblem::NoDispersions)
    );
    let (field, problem) = invalid(load(&format!("{BETA}, {BETA}"), ""));
    assert_eq!(field, "dispersions[1].name");
    assert_eq!(
        problem,
        SpecProblem::DuplicateDispersion {
            name: "beta0".into()
        }
    );
    let only = BETA.replace("))", "), only: [\"nobody\"])");
    let (field, problem) = invalid(load(&only, ""));
    assert_eq!(field, "dispersions[0].only");
    assert!(
        matches!(problem, SpecProblem::UnknownDesign { ref name, ref designs } if name == "nobody" && designs.len() == 1),
        "{problem}"
    );
    let req = r#"AtMost(name: "r", metric: "channels.*.nonsense", limit: 1.0)"#;
    let (field, problem) = invalid(load(BETA, req));
    assert_eq!(field, "requirements[0].metric");
    match problem {
        SpecProblem::Pattern(p) => {
            assert_eq!(p.text, "channels.*.nonsense");
            assert!(matches!(p.hint, PatternHint::Near { ref first, .. } if first == "channels"));
        }
        other => panic!("{other}"),
    }
    // A run count out of range stays a located parse error with its sentence.
    let e = Prepared::load(&campaign(&d, "0", BETA, "")).unwrap_err();
    assert!(matches!(e, CampaignError::Parse { .. }), "{e}");
    assert!(
        e.to_string()
            .contains("0 runs: a campaign plans 1 to 10000000 runs"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn runs_shards_and_threads_the_campaign_does_not_have_are_selection_errors() {
    let d = folder("selection");
    let p = Prepared::load(&campaign(&d, "4", BETA, "")).unwrap();
    let run = |runs: Option<u64>, jobs: usize| {
        let options = Options {
            runs,
            jobs,
            shard: None,
            started: None,
        };
        run_campaign(
            &p,
            "campaign.ron",
            &d.join("out"),
            options,
            &mut |_| {},
            &|| rlv_campaign::Halt::No,
        )
        .unwrap_err()
    };
    let selection = |e: CampaignError| match e {
        CampaignError::Selection(s) => s,
        other => panic!("not a selection: {other}"),
    };
    assert_eq!(selection(run(Some(0), 1)), SelectionError::NoRuns);
    assert_eq!(
        selection(run(None, 2000)),
        SelectionError::TooManyJobs { jobs: 2000 }
    );
    assert_eq!(
        selection("3/2".parse::<Shard>().unwrap_err()),
        SelectionError::ShardSyntax { text: "3/2".into() }
    );
    let shard = Shard {
        index: 0,
        count: 10,
    };
    assert_eq!(
        selection(shard.runs(5).unwrap_err()),
        SelectionError::TooManyShards { shard, total: 5 }
    );
    assert_eq!(
        selection(Shard::from_slurm(|_| None).unwrap_err()),
        SelectionError::SlurmNoTask
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn folders_that_are_not_results_are_named_by_variant() {
    let d = folder("results");
    match merge(&d, None).unwrap_err() {
        CampaignError::Results {
            problem: ResultsProblem::NoShards,
            ..
        } => {}
        other => panic!("{other}"),
    }
    std::fs::write(d.join("manifest.json"), "{}").unwrap();
    match read_manifest(&d).unwrap_err() {
        CampaignError::Results {
            path,
            problem: ResultsProblem::ManifestVersion { .. },
        } => assert!(path.ends_with("manifest.json")),
        other => panic!("{other}"),
    }
    let _ = std::fs::remove_dir_all(&d);
}
