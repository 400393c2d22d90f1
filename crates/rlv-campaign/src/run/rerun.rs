//! The rerun of one run of a campaign, compared with its row in `runs.csv`.

use std::path::{Path, PathBuf};

use super::{
    add_files, check_controllers, check_hashes, hold, preflight, read_manifest, run_one, verify,
};
use crate::error::{CampaignError, SelectionError};
use crate::spec::Prepared;
use crate::supplied::Controllers;
use crate::table::{self, RunRow, RunsLayout, RunsTable};

/// One design of a rerun run, compared with its row.
#[derive(Debug, Clone, PartialEq)]
pub struct Rerun {
    /// The design.
    pub design: String,
    /// The trajectory written, relative to the results folder.
    pub trajectory: String,
    /// The columns whose text differs from the campaign's row (empty: bit for bit the same).
    pub differences: Vec<(String, String, String)>,
}

/// Runs run `run` of the campaign in `dir` again, for every design or the one named, writing
/// its trajectory to `dir/rerun/` (recorded in the manifest's `added`) as the campaign keeps
/// one (at the scenario's log rate, or every sample with `retention.full_rate`: a kept run's
/// rerun is the same bytes as its kept trajectory), and compares
/// each row with the campaign's. `campaign_file` replaces the manifest's path to the campaign
/// file (run from another folder); the files must hash as they did, and the folder's files
/// must be what its manifest records ([`verify`]). The folder is held for the whole rerun.
/// Results made with supplied controllers are refused: [`rerun_with`] reruns them.
pub fn rerun(
    dir: &Path,
    run: u64,
    design: Option<&str>,
    campaign_file: Option<&Path>,
) -> Result<Vec<Rerun>, CampaignError> {
    rerun_with(dir, run, design, campaign_file, Controllers::new())
}

/// [`rerun`] of results made with `controllers` supplied ([`crate::supplied`]): the same
/// designs must be supplied, with the descriptions the manifest records.
pub fn rerun_with(
    dir: &Path,
    run: u64,
    design: Option<&str>,
    campaign_file: Option<&Path>,
    controllers: Controllers,
) -> Result<Vec<Rerun>, CampaignError> {
    let _held = hold(
        dir,
        rlv_files::LockMode::Exclusive,
        &format!("rlv-sim campaign rerun --run {run}"),
    )?;
    preflight(dir)?;
    let manifest = read_manifest(dir)?;
    verify(dir, &manifest)?;
    let file =
        campaign_file.map_or_else(|| PathBuf::from(&manifest.campaign_file), Path::to_path_buf);
    // Refused before the campaign is checked (which runs its designs).
    check_controllers(&file.display().to_string(), &controllers, &manifest)?;
    let mut p = Prepared::load_with(&file, controllers)?;
    check_hashes(&p, &manifest)?;
    // At the rate the campaign kept its trajectories: the campaign file's, or every sample for
    // results of a version that kept nothing else.
    if let Some(kept) = manifest.retained.first() {
        p.campaign.retention.full_rate = kept.full_rate;
    }
    let folder = dir.display().to_string();
    if manifest.shard.is_none() && run >= manifest.runs_done {
        return Err(SelectionError::RunOutOfRange {
            run,
            folder,
            runs_done: manifest.runs_done,
        }
        .into());
    }
    let designs: Vec<usize> = match design {
        None => (0..p.designs.len()).collect(),
        Some(name) => match p.designs.iter().position(|d| d.name == name) {
            Some(i) => vec![i],
            None => {
                return Err(SelectionError::UnknownDesign {
                    name: name.to_owned(),
                    designs: manifest.designs.clone(),
                }
                .into())
            }
        },
    };
    // The run's rows are looked up, not counted: a table may hold only some runs (the first
    // runs that `cargo xtask campaigns` commits), in order.
    let layout = RunsLayout::of_campaign(&p, None);
    let runs = RunsTable::read_csv(&dir.join("runs.csv"), &layout)?;
    let rows: Vec<&RunRow> = runs.rows.iter().filter(|r| r.run == run).collect();
    if rows.is_empty() {
        return Err(SelectionError::NoRow { run, folder }.into());
    }
    let names: Vec<String> = p.designs.iter().map(|d| d.name.clone()).collect();
    std::fs::create_dir_all(dir.join("rerun")).map_err(|source| CampaignError::Io {
        path: dir.join("rerun").display().to_string(),
        what: "creating the rerun folder",
        source,
    })?;
    let mut out = Vec::new();
    for d in designs {
        let values = p.values(run);
        let trajectory = format!("rerun/{}-run{run:06}.parquet", names[d]);
        // Without a stop, a run is never abandoned.
        let Some((row, _)) = run_one(&p, run, d, &values, Some(&dir.join(&trajectory)), None)?
        else {
            continue;
        };
        let now = table::csv_fields(&row, &names);
        let then = rows.iter().find(|r| r.design == d);
        let differences = match then {
            None => vec![("design".into(), "(no row)".into(), names[d].clone())],
            Some(then) => runs
                .columns
                .iter()
                .zip(now.iter().zip(table::csv_fields(then, &names).iter()))
                .filter(|(_, (a, b))| a != b)
                .map(|(c, (a, b))| (c.clone(), b.to_owned(), a.clone()))
                .collect(),
        };
        out.push(Rerun {
            design: names[d].clone(),
            trajectory,
            differences,
        });
    }
    // A run whose scenario or controller could not be made has no trajectory.
    let written: Vec<String> = out
        .iter()
        .map(|r| r.trajectory.clone())
        .filter(|t| dir.join(t).is_file())
        .collect();
    add_files(dir, &written)?;
    Ok(out)
}
