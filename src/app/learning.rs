//! A task's learning settings (thesis Ch. 5–6): the parameters every version of its
//! template is trained with ([`LearnParams`]), the one-version override of `POST
//! …/train`, the public flag (docs/access.md), and what a stored version records beside
//! the template (the K choice per dataset, the code version).
//!
//! Parameters arrive as a JSON object naming any subset of [`LearnParams`]'s members; the
//! members given replace the current values (the task's, or the defaults), the others
//! stay. Every member is checked on its own, so an error names it as a JSON pointer
//! (`/params/folds`).

use super::{App, AppError, AppResult};
use crate::store::TaskSettingsRecord;
use serde::{Deserialize, Serialize};
use spat_core::learn::{
    FittedDataset, KSelection, LearnParams, Reference, TrainedTemplate, ValidParams,
};
use utoipa::ToSchema;

/// The code that trained a version: the crate version, and the git commit when the build
/// was given one (`SPAT_GIT_HASH` at build time).
pub fn code_version() -> String {
    match option_env!("SPAT_GIT_HASH") {
        Some(h) if !h.is_empty() => format!("spat {} ({h})", env!("CARGO_PKG_VERSION")),
        _ => format!("spat {}", env!("CARGO_PKG_VERSION")),
    }
}

/// How K was chosen for one dataset of a version: the method, the K, and the score of
/// every K tried (`spat_core::learn::kselect`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct DatasetSelection {
    /// The dataset key, `item|reference`.
    pub key: String,
    pub item: String,
    pub reference: Reference,
    /// Points in the dataset.
    pub n: usize,
    pub selection: KSelection,
}

/// What a stored version's JSON holds: the template, and the K choice of every trained
/// dataset (the datasets themselves, with their points, are stored apart).
#[derive(Serialize)]
pub struct StoredTemplate<'a> {
    #[serde(flatten)]
    pub template: &'a TrainedTemplate,
    pub k_selection: Vec<DatasetSelection>,
}

/// The K choice of every trained dataset.
pub fn selections(datasets: &[FittedDataset]) -> Vec<DatasetSelection> {
    datasets
        .iter()
        .map(|d| DatasetSelection {
            key: d.dataset.key.clone(),
            item: d.dataset.item.clone(),
            reference: d.dataset.reference.clone(),
            n: d.dataset.points.len(),
            selection: d.selection.clone(),
        })
        .collect()
}

/// The members of a stored version's JSON beside the template itself; a version stored
/// before they existed reads as empty.
#[derive(Debug, Default, Deserialize)]
pub struct StoredExtras {
    #[serde(default)]
    pub k_selection: Vec<DatasetSelection>,
}

/// Only the parameters of a stored version (a cheap read of the history).
#[derive(Debug, Deserialize)]
pub struct StoredParams {
    #[serde(default)]
    pub params: LearnParams,
}

/// The members of [`LearnParams`] as JSON names, in declaration order.
fn param_names() -> Vec<String> {
    match serde_json::to_value(LearnParams::default()) {
        Ok(serde_json::Value::Object(m)) => m.keys().cloned().collect(),
        _ => Vec::new(),
    }
}

/// `base` with the members of `patch` (a JSON object) replaced, checked. `at` is the JSON
/// pointer of the object in the request (`/params`), used in errors.
pub fn merge_params(
    at: &str,
    base: &LearnParams,
    patch: &serde_json::Value,
) -> AppResult<ValidParams> {
    let serde_json::Value::Object(members) = patch else {
        return Err(AppError::invalid(
            at,
            "must be an object of learning parameters",
        ));
    };
    let names = param_names();
    let mut merged = match serde_json::to_value(base) {
        Ok(serde_json::Value::Object(m)) => m,
        _ => return Err(AppError::internal("parameters are not a JSON object")),
    };
    for (k, v) in members {
        let field = format!("{at}/{k}");
        if !names.contains(k) {
            return Err(AppError::invalid(
                field,
                format!("is not a learning parameter (known: {})", names.join(", ")),
            ));
        }
        // Decoding the member alone names it when its type is wrong.
        let alone = serde_json::json!({ k: v });
        serde_json::from_value::<LearnParams>(alone)
            .map_err(|e| AppError::invalid(field.clone(), strip_position(&e.to_string())))?;
        merged.insert(k.clone(), v.clone());
    }
    let params: LearnParams = serde_json::from_value(serde_json::Value::Object(merged))
        .map_err(|e| AppError::invalid(at, e.to_string()))?;
    params
        .check()
        .map_err(|e| AppError::invalid(format!("{at}/{}", e.field()), e.0))
}

/// serde's message without its " at line 1 column 9" suffix (the position is within the
/// one-member object decoded above, meaningless to the caller).
fn strip_position(msg: &str) -> String {
    match msg.rfind(" at line ") {
        Some(i) => msg[..i].to_string(),
        None => msg.to_string(),
    }
}

/// A task's settings as the use cases read them.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskSettings {
    pub params: LearnParams,
    pub public: bool,
}

impl TaskSettings {
    fn of(rec: Option<TaskSettingsRecord>) -> AppResult<TaskSettings> {
        let Some(rec) = rec else {
            return Ok(TaskSettings {
                params: LearnParams::default(),
                public: false,
            });
        };
        let params = serde_json::from_str(&rec.params).map_err(|e| {
            AppError::internal(format!(
                "stored parameters of task {} could not be read: {e}",
                rec.task_id
            ))
        })?;
        Ok(TaskSettings {
            params,
            public: rec.public != 0,
        })
    }
}

impl App {
    /// The learning settings of task `id` (the defaults when none were set).
    pub async fn task_settings(&self, id: i64) -> AppResult<TaskSettings> {
        TaskSettings::of(self.store.task_settings(id).await?)
    }

    /// Stores the settings of task `id`.
    pub(super) async fn put_task_settings(
        &self,
        id: i64,
        params: &LearnParams,
        public: bool,
    ) -> AppResult<()> {
        let json = serde_json::to_string(params).map_err(|e| AppError::internal(e.to_string()))?;
        self.store.put_task_settings(id, &json, public).await?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn field_of(e: AppError) -> String {
        match e {
            AppError::Invalid { field, .. } => field,
            other => panic!("not an invalid-field error: {other:?}"),
        }
    }

    #[test]
    fn members_replace_the_base_and_errors_name_the_member() {
        let base = LearnParams {
            seed: 9,
            ..Default::default()
        };
        let p = merge_params("/params", &base, &json!({"folds": 5})).unwrap();
        assert_eq!((p.folds, p.seed), (5, 9));
        for (bad, at) in [
            (json!({"folds": 1}), "/params/folds"),
            (json!({"folds": "ten"}), "/params/folds"),
            (json!({"k_method": "magic"}), "/params/k_method"),
            (json!({"fold": 3}), "/params/fold"),
            (json!({"alpha": 2.0}), "/params/alpha"),
            (json!({"seed": -1}), "/params/seed"),
            (json!([1]), "/params"),
        ] {
            let e = merge_params("/params", &base, &bad).unwrap_err();
            assert_eq!(field_of(e), at, "{bad}");
        }
    }

    #[test]
    fn versions_stored_before_k_method_read_as_the_default() {
        let old = r#"{"params": {"seed": 3, "folds": 10}, "models": []}"#;
        let p: StoredParams = serde_json::from_str(old).unwrap();
        assert_eq!(p.params.k_method, spat_core::learn::KMethod::default());
        assert_eq!(p.params.seed, 3);
        let x: StoredExtras = serde_json::from_str(old).unwrap();
        assert!(x.k_selection.is_empty());
    }

    #[test]
    fn code_version_names_the_crate() {
        assert!(code_version().starts_with(concat!("spat ", env!("CARGO_PKG_VERSION"))));
    }
}
