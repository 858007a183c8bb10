//! The registry: one module per paper artifact, one line in [`ALL`] each.
//!
//! To add an artifact: write `artifacts/<id>.rs` with
//! `pub const ARTIFACT: Artifact = Artifact { id, title, paper_item, run };`,
//! add `mod <id>;` below and `<id>::ARTIFACT` to [`ALL`].

use super::Artifact;

mod arm_convergence;
mod fig1;
mod fig4;
mod fig6;
mod fig7;
mod fig8;
mod table2;
mod table3;
mod table4;

/// Every artifact, in report order.
pub const ALL: &[Artifact] = &[
    fig1::ARTIFACT,
    fig4::ARTIFACT,
    fig6::ARTIFACT,
    fig7::ARTIFACT,
    fig8::ARTIFACT,
    table2::ARTIFACT,
    table3::ARTIFACT,
    table4::ARTIFACT,
    arm_convergence::ARTIFACT,
];

/// The artifact with this id.
pub fn find(id: &str) -> Option<&'static Artifact> {
    ALL.iter().find(|artifact| artifact.id == id)
}

/// Every id, in registry order.
pub fn ids() -> Vec<&'static str> {
    ALL.iter().map(|artifact| artifact.id).collect()
}

/// The artifacts named by `ids` in that order (ids already validated by the
/// flag parser; unknown ones are skipped); all of them if `ids` is empty.
pub fn select(ids: &[String]) -> Vec<&'static Artifact> {
    if ids.is_empty() {
        return ALL.iter().collect();
    }
    ids.iter().filter_map(|id| find(id)).collect()
}
