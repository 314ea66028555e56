//! What the plugin keeps across frames: one slot per reflection pass (its
//! camera, its texture and the texture's size, its mirror copies), and the
//! black image of a mirror without a pass.

use std::ops::Range;

use bevy::prelude::*;

use crate::materials::MirrorMaterial;

/// The pass cameras, their textures and mirror copies, kept across frames.
#[derive(Resource, Default)]
pub(crate) struct PassPool {
    /// Slot `i` draws pass `i + 1`.
    pub slots: Vec<Slot>,
    /// The reflection of a mirror without a pass, made once.
    pub black: Option<Handle<Image>>,
}

/// What one reflection pass is drawn with.
pub(crate) struct Slot {
    /// Its [`PassCamera`](super::components::PassCamera).
    pub camera: Entity,
    /// The camera's colour target.
    pub image: Handle<Image>,
    /// Its size.
    pub size: UVec2,
    /// The mirrors drawn in the pass, in the plan's mirror order.
    pub mirrors: Vec<MirrorCopy>,
}

/// A [`PassMirror`](super::components::PassMirror) entity of a slot.
pub(crate) struct MirrorCopy {
    /// The copy.
    pub entity: Entity,
    /// Its own material.
    pub material: Handle<MirrorMaterial>,
    /// The mirror entity it stands for.
    pub mirror: Entity,
}

impl Slot {
    /// Despawns the camera and the copies (commands, applied at the next
    /// sync point) and drops the texture.
    pub(crate) fn despawn(self, commands: &mut Commands, images: &mut Assets<Image>) {
        commands.entity(self.camera).despawn();
        for copy in self.mirrors {
            commands.entity(copy.entity).despawn();
        }
        images.remove(self.image.id());
    }
}

/// Which slots a frame despawns and spawns: the pool keeps the first
/// `min(have, wanted)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct SlotChanges {
    /// Slot indices to despawn (the last ones).
    pub despawn: Range<usize>,
    /// Slot indices to spawn (after the kept ones).
    pub spawn: Range<usize>,
}

impl SlotChanges {
    /// From `have` slots to `wanted`.
    pub(crate) fn new(have: usize, wanted: usize) -> SlotChanges {
        SlotChanges {
            despawn: wanted.min(have)..have,
            spawn: have.min(wanted)..wanted,
        }
    }

    /// The slots kept (and updated).
    pub(crate) fn kept(&self) -> Range<usize> {
        0..self.despawn.start
    }
}

/// Whether a slot's copies stand for `mirrors` in that order: when not,
/// they are made again.
pub(crate) fn copies_match(
    copies: &[MirrorCopy],
    mirrors: impl ExactSizeIterator<Item = Entity>,
) -> bool {
    copies.len() == mirrors.len() && copies.iter().zip(mirrors).all(|(c, m)| c.mirror == m)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Passes 3 -> 1: slots 1 and 2 go, slot 0 stays; 1 -> 3: two come
    /// after it; 2 -> 2: nothing changes; 0 -> 2: two come, none stays.
    #[test]
    fn slot_changes() {
        let fewer = SlotChanges::new(3, 1);
        assert_eq!(
            (fewer.despawn.clone(), fewer.spawn.len(), fewer.kept()),
            (1..3, 0, 0..1)
        );
        let more = SlotChanges::new(1, 3);
        assert_eq!(
            (more.despawn.len(), more.spawn.clone(), more.kept()),
            (0, 1..3, 0..1)
        );
        let same = SlotChanges::new(2, 2);
        assert_eq!(
            (same.despawn.len(), same.spawn.len(), same.kept()),
            (0, 0, 0..2)
        );
        let first = SlotChanges::new(0, 2);
        assert_eq!(
            (first.despawn.len(), first.spawn.clone(), first.kept()),
            (0, 0..2, 0..0)
        );
        let none = SlotChanges::new(2, 0);
        assert_eq!(
            (none.despawn.clone(), none.spawn.len(), none.kept()),
            (0..2, 0, 0..0)
        );
    }

    /// Copies match their mirrors only as many and in the same order.
    #[test]
    fn copies_match_their_mirrors() {
        let e = |i| Entity::from_raw_u32(i).unwrap();
        let copies: Vec<MirrorCopy> = [1, 2]
            .into_iter()
            .map(|m| MirrorCopy {
                entity: e(10 + m),
                material: Handle::default(),
                mirror: e(m),
            })
            .collect();
        assert!(copies_match(&copies, [e(1), e(2)].into_iter()));
        assert!(!copies_match(&copies, [e(2), e(1)].into_iter()), "order");
        assert!(!copies_match(&copies, [e(1)].into_iter()), "fewer");
        assert!(
            !copies_match(&copies, [e(1), e(2), e(3)].into_iter()),
            "more"
        );
        assert!(copies_match(&[], std::iter::empty()));
    }
}
