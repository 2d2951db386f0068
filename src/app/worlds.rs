//! Worlds, world configurations and the item catalogue (thesis §4.2).

use super::validate::{self, footprint, name};
use super::{AdminGrant, App, AppError, AppResult, Paged};
use crate::store::{ConfigurationRecord, ItemRecord, Page, WorldRecord};
use serde::{Deserialize, Serialize};
use spat_core::model::{Footprint, Layout};
use std::collections::HashSet;
use utoipa::ToSchema;

/// A world configuration to create: a name and the thesis's layout JSON.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct NewConfiguration {
    pub name: String,
    #[serde(flatten)]
    pub layout: Layout,
}

/// A world to create, with at least one configuration.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct NewWorld {
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub configurations: Vec<NewConfiguration>,
}

#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewItem {
    pub name: String,
    pub footprint: Footprint,
}

impl App {
    /// Creates a world with its configurations.
    pub async fn create_world(&self, _: &AdminGrant, w: NewWorld) -> AppResult<WorldRecord> {
        name("name", &w.name)?;
        validate::description(&w.description)?;
        if w.configurations.is_empty() || w.configurations.len() > 1000 {
            return Err(AppError::invalid(
                "configurations",
                "a world needs 1 to 1000 configurations",
            ));
        }
        let mut seen = HashSet::new();
        let mut configs = Vec::with_capacity(w.configurations.len());
        for (i, c) in w.configurations.into_iter().enumerate() {
            name(&format!("configurations[{i}].name"), &c.name)?;
            if !seen.insert(c.name.clone()) {
                return Err(AppError::invalid(
                    format!("configurations[{i}].name"),
                    "is used twice",
                ));
            }
            validate::layout(&format!("configurations[{i}]"), &c.layout)?;
            configs.push((c.name, c.layout));
        }
        Ok(self
            .store
            .create_world(&w.name, &w.description, &configs)
            .await?)
    }

    pub async fn list_worlds(&self, page: Page) -> AppResult<Paged<WorldRecord>> {
        let (items, total) = self.store.list_worlds(page).await?;
        Ok(Paged::new(items, total, page))
    }

    pub async fn get_world(&self, id: i64) -> AppResult<WorldRecord> {
        Ok(self.store.get_world(id).await?)
    }

    /// Deletes a world, its configurations, tasks and their placements.
    pub async fn delete_world(&self, _: &AdminGrant, id: i64) -> AppResult<()> {
        Ok(self.store.delete_world(id).await?)
    }

    pub async fn add_configuration(
        &self,
        _: &AdminGrant,
        world_id: i64,
        c: NewConfiguration,
    ) -> AppResult<ConfigurationRecord> {
        name("name", &c.name)?;
        validate::layout("", &c.layout)?;
        Ok(self
            .store
            .add_configuration(world_id, &c.name, &c.layout)
            .await?)
    }

    pub async fn list_configurations(&self, world_id: i64) -> AppResult<Vec<ConfigurationRecord>> {
        self.store.get_world(world_id).await?;
        Ok(self.store.list_configurations(world_id).await?)
    }

    pub async fn get_configuration(&self, id: i64) -> AppResult<ConfigurationRecord> {
        Ok(self.store.get_configuration(id).await?)
    }

    /// Adds an item type to the catalogue.
    pub async fn create_item(&self, _: &AdminGrant, i: NewItem) -> AppResult<ItemRecord> {
        name("name", &i.name)?;
        footprint("footprint", &i.footprint)?;
        Ok(self.store.create_item(&i.name, i.footprint).await?)
    }

    pub async fn list_items(&self, page: Page) -> AppResult<Paged<ItemRecord>> {
        let (items, total) = self.store.list_items(page).await?;
        Ok(Paged::new(items, total, page))
    }
}
