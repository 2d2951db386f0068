//! CSV exports for papers and spreadsheets: a task's placements, the datasets of Alg. 2
//! (points, before flags, hard labels), a template's models (π, ψ, Φ, K, means,
//! covariances; thesis Eq. 5.2, 6.1) and plans (Alg. 3/4). One header row, then one row
//! per record; RFC 4180 quoting; numbers as Rust prints them (shortest round-trip form).

use super::placement::PlanView;
use super::tasks::TaskPlacement;
use super::templates::{TemplateQuery, Weights, weigh};
use super::{App, AppError, AppResult};
use spat_core::learn::{Dataset, FittedDataset, RefKind, Reference, TrainedTemplate};

/// One CSV document being written.
struct Csv(String);

impl Csv {
    fn new(header: &[&str]) -> Csv {
        let mut c = Csv(String::new());
        c.row(header.iter().map(|h| h.to_string()));
        c
    }

    fn row(&mut self, cells: impl IntoIterator<Item = String>) {
        for (i, cell) in cells.into_iter().enumerate() {
            if i > 0 {
                self.0.push(',');
            }
            if cell.contains([',', '"', '\n', '\r']) {
                self.0.push('"');
                self.0.push_str(&cell.replace('"', "\"\""));
                self.0.push('"');
            } else {
                self.0.push_str(&cell);
            }
        }
        self.0.push_str("\r\n");
    }
}

fn kind(r: &Reference) -> String {
    match r.kind {
        RefKind::Surface => "surface",
        RefKind::Poi => "poi",
        RefKind::Item => "item",
    }
    .to_string()
}

/// Placements: one row each, pose in the surface frame.
pub fn placements_csv(rows: &[TaskPlacement]) -> String {
    let mut c = Csv::new(&[
        "id",
        "session_id",
        "configuration_id",
        "item",
        "surface",
        "x",
        "y",
        "theta",
        "seq",
        "created_at",
    ]);
    for r in rows {
        let p = &r.placement;
        c.row([
            p.id.to_string(),
            p.session_id.to_string(),
            r.configuration_id.to_string(),
            p.item.clone(),
            p.surface.clone(),
            p.pose.x.to_string(),
            p.pose.y.to_string(),
            p.pose.theta.to_string(),
            p.seq.to_string(),
            p.created_at.to_string(),
        ]);
    }
    c.0
}

/// Every model of a template: π, ψ, Φ, validity, K, the chosen cluster's mean and
/// covariance (upper triangle, x/y/θ).
pub fn template_csv(t: &TrainedTemplate, valid_only: bool) -> String {
    let mut c = Csv::new(&[
        "key",
        "item",
        "reference_kind",
        "reference_name",
        "pi",
        "psi",
        "phi",
        "valid",
        "n",
        "k",
        "cluster",
        "cluster_size",
        "mean_x",
        "mean_y",
        "mean_theta",
        "cov_xx",
        "cov_xy",
        "cov_xtheta",
        "cov_yy",
        "cov_ytheta",
        "cov_thetatheta",
    ]);
    for m in t.models.iter().filter(|m| !valid_only || m.valid) {
        let s = &m.covariance;
        c.row([
            m.key.clone(),
            m.item.clone(),
            kind(&m.reference),
            m.reference.name.clone(),
            m.pi.to_string(),
            m.psi.to_string(),
            m.phi.to_string(),
            m.valid.to_string(),
            m.n.to_string(),
            m.k.to_string(),
            m.cluster.to_string(),
            m.cluster_size.to_string(),
            m.mean.x.to_string(),
            m.mean.y.to_string(),
            m.mean.theta.to_string(),
            s[0][0].to_string(),
            s[0][1].to_string(),
            s[0][2].to_string(),
            s[1][1].to_string(),
            s[1][2].to_string(),
            s[2][2].to_string(),
        ]);
    }
    c.0
}

#[derive(serde::Deserialize)]
struct DatasetsDoc {
    datasets: Vec<FittedDataset>,
    #[serde(default)]
    pruned: Vec<Dataset>,
}

/// Every point of every dataset (trained and pruned): the pose in the reference frame,
/// the before flag, the session, and for trained datasets the hard cluster label (the
/// number of components for points the uniform background explains best).
pub fn datasets_csv(json: &str) -> AppResult<String> {
    let doc: DatasetsDoc = serde_json::from_str(json)
        .map_err(|e| AppError::internal(format!("stored datasets could not be read: {e}")))?;
    let mut c = Csv::new(&[
        "key",
        "item",
        "reference_kind",
        "reference_name",
        "kept",
        "point",
        "x",
        "y",
        "theta",
        "before",
        "session",
        "label",
        "k",
    ]);
    let mut rows = |d: &Dataset, labels: Option<(&[usize], usize)>| {
        for (i, p) in d.points.iter().enumerate() {
            c.row([
                d.key.clone(),
                d.item.clone(),
                kind(&d.reference),
                d.reference.name.clone(),
                d.kept.to_string(),
                i.to_string(),
                p.pose.x.to_string(),
                p.pose.y.to_string(),
                p.pose.theta.to_string(),
                p.before.to_string(),
                p.session.to_string(),
                labels
                    .and_then(|(l, _)| l.get(i))
                    .map(|l| l.to_string())
                    .unwrap_or_default(),
                labels.map(|(_, k)| k.to_string()).unwrap_or_default(),
            ]);
        }
    };
    for d in &doc.datasets {
        rows(&d.dataset, Some((&d.labels, d.components.len())));
    }
    for d in &doc.pruned {
        rows(d, None);
    }
    Ok(c.0)
}

/// A plan's steps in order, with the world poses when it was grounded.
pub fn plan_csv(p: &PlanView) -> String {
    let mut c = Csv::new(&[
        "step",
        "item",
        "reference_kind",
        "reference_name",
        "pi",
        "phi",
        "valid",
        "pinned",
    ]);
    for (i, s) in p.plan.steps.iter().enumerate() {
        c.row([
            (i + 1).to_string(),
            s.item.clone(),
            kind(&s.reference),
            s.reference.name.clone(),
            s.pi.to_string(),
            s.phi.to_string(),
            s.valid.to_string(),
            s.pinned.to_string(),
        ]);
    }
    c.0
}

impl App {
    /// A template version's models as CSV (the same version, α/δ and `valid` choice as
    /// the JSON view).
    pub async fn template_csv(&self, id: i64, q: TemplateQuery) -> AppResult<String> {
        let l = self.load_template(id, q.version).await?;
        let w = Weights {
            alpha: q.alpha,
            delta: q.delta,
        };
        let reweighed = weigh(&l.template, w)?;
        let t = reweighed.as_ref().unwrap_or(&l.template);
        Ok(template_csv(t, q.valid == Some(true)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_are_quoted_when_they_must_be() {
        let mut c = Csv::new(&["a", "b"]);
        c.row(["plain".to_string(), "with, comma and \"quote\"".to_string()]);
        assert_eq!(c.0, "a,b\r\nplain,\"with, comma and \"\"quote\"\"\"\r\n");
    }
}
