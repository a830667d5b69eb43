//! Snapshots of a system's whole running state, for checkpoints that resume bit for bit.
//!
//! A snapshot holds the particle columns (optional ones included), every emitter's random
//! stream and counters, every fire's spines and pieces, velocity Verlet's end-of-step forces,
//! each interaction's own state (a pair law's neighbour list), the particles parked while their
//! emitter is out of view (each with the time it was parked), and the clock; not the
//! configuration, which the scene provides again.
//! The format is little-endian binary: a magic word, a version, the data, and an FNV-1a
//! checksum of all that precedes it. A truncated, corrupt or foreign snapshot is refused.

use crate::emitter::EmitterState;
use crate::fire::{FireState, Piece, Spine};
use crate::particles::Particles;
use crate::rng::Stream;
use crate::system::{ParticleSystem, RunState};
use glam::{DVec3, Vec3, Vec4};

const MAGIC: &[u8; 8] = b"MOTESNAP";
/// Version of the snapshot layout; bumped whenever it changes.
pub const SNAPSHOT_VERSION: u32 = 7;

/// Why a snapshot could not be restored.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SnapshotError {
    /// Not a motes snapshot at all.
    NotASnapshot,
    /// Written by another version of the layout.
    Version(u32),
    /// Cut short, or longer than it says.
    Truncated,
    /// The checksum does not match: the data was altered.
    Corrupt,
    /// It does not fit this system (another scene, another capacity).
    Mismatch(String),
}

impl std::fmt::Display for SnapshotError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SnapshotError::NotASnapshot => write!(f, "not a motes checkpoint (wrong magic number)"),
            SnapshotError::Version(v) => {
                write!(f, "checkpoint layout version {v}, this build reads version {SNAPSHOT_VERSION}")
            }
            SnapshotError::Truncated => write!(f, "the checkpoint is truncated"),
            SnapshotError::Corrupt => write!(f, "the checkpoint's checksum does not match: it is corrupt"),
            SnapshotError::Mismatch(m) => write!(f, "the checkpoint does not fit this scene: {m}"),
        }
    }
}

impl std::error::Error for SnapshotError {}

/// FNV-1a, 64 bits.
#[must_use]
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3))
}

struct Writer(Vec<u8>);

impl Writer {
    fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f32s(&mut self, v: &[f32]) {
        self.u64(v.len() as u64);
        v.iter().for_each(|x| self.u32(x.to_bits()));
    }
    fn f64s(&mut self, v: &[f64]) {
        self.u64(v.len() as u64);
        v.iter().for_each(|x| self.u64(x.to_bits()));
    }
    fn d3s(&mut self, v: &[DVec3]) {
        self.u64(v.len() as u64);
        v.iter().flat_map(|x| x.to_array()).for_each(|x| self.u64(x.to_bits()));
    }
    fn v3s(&mut self, v: &[Vec3]) {
        self.u64(v.len() as u64);
        v.iter().flat_map(|x| x.to_array()).for_each(|x| self.u32(x.to_bits()));
    }
    fn v4s(&mut self, v: &[Vec4]) {
        self.u64(v.len() as u64);
        v.iter().flat_map(|x| x.to_array()).for_each(|x| self.u32(x.to_bits()));
    }
}

struct Reader<'a>(&'a [u8]);

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], SnapshotError> {
        if self.0.len() < n {
            return Err(SnapshotError::Truncated);
        }
        let (a, b) = self.0.split_at(n);
        self.0 = b;
        Ok(a)
    }
    fn u8(&mut self) -> Result<u8, SnapshotError> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> Result<u32, SnapshotError> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().expect("4 bytes")))
    }
    fn u64(&mut self) -> Result<u64, SnapshotError> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().expect("8 bytes")))
    }
    fn len(&mut self, unit: usize) -> Result<usize, SnapshotError> {
        let n = self.u64()? as usize;
        if n.checked_mul(unit).is_none_or(|b| b > self.0.len()) {
            return Err(SnapshotError::Truncated);
        }
        Ok(n)
    }
    fn f32s(&mut self) -> Result<Vec<f32>, SnapshotError> {
        let n = self.len(4)?;
        (0..n).map(|_| self.u32().map(f32::from_bits)).collect()
    }
    fn f64s(&mut self) -> Result<Vec<f64>, SnapshotError> {
        let n = self.len(8)?;
        (0..n).map(|_| self.u64().map(f64::from_bits)).collect()
    }
    fn d3s(&mut self) -> Result<Vec<DVec3>, SnapshotError> {
        let n = self.len(24)?;
        (0..n)
            .map(|_| {
                Ok(DVec3::new(f64::from_bits(self.u64()?), f64::from_bits(self.u64()?), f64::from_bits(self.u64()?)))
            })
            .collect()
    }
    fn v3s(&mut self) -> Result<Vec<Vec3>, SnapshotError> {
        let n = self.len(12)?;
        (0..n)
            .map(|_| {
                Ok(Vec3::new(f32::from_bits(self.u32()?), f32::from_bits(self.u32()?), f32::from_bits(self.u32()?)))
            })
            .collect()
    }
    fn v4s(&mut self) -> Result<Vec<Vec4>, SnapshotError> {
        let n = self.len(16)?;
        (0..n)
            .map(|_| {
                Ok(Vec4::new(
                    f32::from_bits(self.u32()?),
                    f32::from_bits(self.u32()?),
                    f32::from_bits(self.u32()?),
                    f32::from_bits(self.u32()?),
                ))
            })
            .collect()
    }
}

impl ParticleSystem {
    /// The running state as bytes (see the module docs).
    #[must_use]
    pub fn snapshot(&self) -> Vec<u8> {
        // Every field of the state, by name: a new one fails to compile here until it is saved.
        let RunState { particles, emitter_states, sub_rngs, fire_states, substep_index, verlet, parked, triggers } =
            &self.state;
        let mut w = Writer(Vec::with_capacity(64 + particles.len() * 80));
        w.0.extend_from_slice(MAGIC);
        w.u32(SNAPSHOT_VERSION);
        w.u64(*substep_index);
        particles.write_snapshot(&mut |kind, data| match data {
            Column::U64(v) => {
                w.u8(kind);
                w.u64(v.len() as u64);
                v.iter().for_each(|x| w.u64(*x));
            }
            Column::U32(v) => {
                w.u8(kind);
                w.u64(v.len() as u64);
                v.iter().for_each(|x| w.u32(*x));
            }
            Column::F32(v) => {
                w.u8(kind);
                w.f32s(v);
            }
            Column::V3(v) => {
                w.u8(kind);
                w.v3s(v);
            }
            Column::V4(v) => {
                w.u8(kind);
                w.v4s(v);
            }
            Column::D3(v) => {
                w.u8(kind);
                w.d3s(v);
            }
            Column::F64(v) => {
                w.u8(kind);
                w.f64s(v);
            }
        });
        w.u8(0xFF);
        w.u64(emitter_states.len() as u64);
        for s in emitter_states {
            let (state, stream) = s.rng.parts();
            w.u64(state);
            w.u64(stream);
            w.u64(s.alive as u64);
            w.u64(s.emitted);
            w.u64(s.dropped);
        }
        w.u64(sub_rngs.len() as u64);
        for r in sub_rngs {
            let (state, stream) = r.parts();
            w.u64(state);
            w.u64(stream);
        }
        w.u64(fire_states.len() as u64);
        for f in fire_states {
            let (state, stream) = f.rng.parts();
            w.u64(state);
            w.u64(stream);
            w.f32s(&f.next_spawn);
            w.u64(f.flames.len() as u64);
            for (base, spine) in &f.flames {
                w.v3s(&[*base]);
                w.v3s(&spine.points);
                w.f32s(&spine.births);
            }
            w.u64(f.pieces.len() as u64);
            for p in &f.pieces {
                w.v3s(&p.spine.points);
                w.f32s(&p.spine.births);
                w.f32s(&[p.broke_at, p.lifespan, p.s0]);
            }
        }
        match verlet.valid_at {
            Some((index, version)) if version == particles.version() => {
                w.u8(1);
                w.u64(index);
                w.v3s(&verlet.accel);
                w.d3s(&verlet.accel64);
                w.f64s(&verlet.energies);
            }
            _ => w.u8(0),
        }
        w.u64(self.interactions.len() as u64);
        for i in &self.interactions {
            let state = i.save_state();
            w.u64(state.len() as u64);
            w.0.extend_from_slice(&state);
        }
        w.u64(parked.len() as u64);
        for q in parked {
            w.u64(q.rows().len() as u64);
            for row in q.rows() {
                write_parked(&mut w, row);
            }
        }
        w.u64(triggers.len() as u64);
        for t in triggers {
            w.u8(u8::from(t.inside));
            w.f32s(&t.fired);
        }
        let sum = fnv1a(&w.0);
        w.u64(sum);
        w.0
    }

    /// Replaces the running state with a snapshot's. The configuration (emitters, forces, …)
    /// must be the one the snapshot was taken with; only what can be checked is checked.
    pub fn restore(&mut self, bytes: &[u8]) -> Result<(), SnapshotError> {
        if bytes.len() < 8 + 4 || &bytes[..8] != MAGIC {
            return Err(SnapshotError::NotASnapshot);
        }
        let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
        if version != SNAPSHOT_VERSION {
            return Err(SnapshotError::Version(version));
        }
        if bytes.len() < 20 {
            return Err(SnapshotError::Truncated);
        }
        let (body, sum) = bytes.split_at(bytes.len() - 8);
        if fnv1a(body) != u64::from_le_bytes(sum.try_into().expect("8 bytes")) {
            return Err(SnapshotError::Corrupt);
        }
        let mut r = Reader(&body[12..]);
        let substep_index = r.u64()?;
        let particles = Particles::read_snapshot(&mut r, self.settings.capacity)?;
        let n = r.len(40)?;
        if n > self.emitters.len() {
            return Err(SnapshotError::Mismatch(format!("it has {n} emitters, the scene {}", self.emitters.len())));
        }
        let mut states = Vec::with_capacity(n);
        for _ in 0..n {
            let rng = Stream::from_parts(r.u64()?, r.u64()?);
            states.push(EmitterState::restored(rng, r.u64()? as usize, r.u64()?, r.u64()?));
        }
        let m = r.len(16)?;
        let mut sub_rngs = Vec::with_capacity(m);
        for _ in 0..m {
            sub_rngs.push(Stream::from_parts(r.u64()?, r.u64()?));
        }
        let nf = r.len(24)?;
        if nf > self.fires.len() {
            return Err(SnapshotError::Mismatch(format!("it has {nf} fires, the scene {}", self.fires.len())));
        }
        let mut fire_states = Vec::with_capacity(nf);
        for _ in 0..nf {
            let rng = Stream::from_parts(r.u64()?, r.u64()?);
            let next_spawn = r.f32s()?;
            let spine = |r: &mut Reader<'_>| -> Result<Spine, SnapshotError> {
                let points = r.v3s()?;
                let births = r.f32s()?;
                if points.len() != births.len() {
                    return Err(SnapshotError::Corrupt);
                }
                Ok(Spine { points, births })
            };
            let n = r.len(16)?;
            let mut flames = Vec::with_capacity(n);
            for _ in 0..n {
                let base = r.v3s()?.first().copied().ok_or(SnapshotError::Corrupt)?;
                flames.push((base, spine(&mut r)?));
            }
            let n = r.len(16)?;
            let mut pieces = Vec::with_capacity(n);
            for _ in 0..n {
                let s = spine(&mut r)?;
                let t = r.f32s()?;
                let [broke_at, lifespan, s0] = t[..] else { return Err(SnapshotError::Corrupt) };
                pieces.push(Piece { spine: s, broke_at, lifespan, s0 });
            }
            if next_spawn.len() != flames.len() {
                return Err(SnapshotError::Corrupt);
            }
            fire_states.push(FireState { flames, pieces, next_spawn, rng });
        }
        let verlet = match r.u8()? {
            0 => None,
            1 => {
                let index = r.u64()?;
                let accel = r.v3s()?;
                let accel64 = r.d3s()?;
                let energies = r.f64s()?;
                if accel.len() != particles.len() && accel64.len() != particles.len() {
                    return Err(SnapshotError::Corrupt);
                }
                Some((index, accel, accel64, energies))
            }
            _ => return Err(SnapshotError::Corrupt),
        };
        let k = r.len(8)?;
        if k != self.interactions.len() {
            return Err(SnapshotError::Mismatch(format!(
                "it has {k} interactions, the scene {}",
                self.interactions.len()
            )));
        }
        let mut interaction_states = Vec::with_capacity(k);
        for _ in 0..k {
            let n = r.len(1)?;
            interaction_states.push(r.take(n)?.to_vec());
        }
        let np = r.len(8)?;
        if np > self.emitters.len() {
            return Err(SnapshotError::Mismatch(format!(
                "it parks particles of {np} emitters, the scene has {}",
                self.emitters.len()
            )));
        }
        let mut parked = Vec::with_capacity(np);
        for _ in 0..np {
            let rows = r.len(PARKED_ROW_BYTES)?;
            let mut q = Vec::with_capacity(rows);
            for _ in 0..rows {
                q.push(read_parked(&mut r)?);
            }
            parked.push(crate::particles::Parked::from_rows(q));
        }
        let waiting: usize = parked.iter().map(|q| q.len()).sum();
        if particles.len() + waiting > particles.capacity() {
            return Err(SnapshotError::Mismatch(format!(
                "it holds {} particles and {waiting} parked, more than the capacity {}",
                particles.len(),
                particles.capacity()
            )));
        }
        let mut particles = particles;
        particles.set_reserved(waiting);
        let nt = r.len(9)?;
        if nt > self.triggers.len() {
            return Err(SnapshotError::Mismatch(format!("it has {nt} triggers, the scene {}", self.triggers.len())));
        }
        let mut triggers = Vec::with_capacity(nt);
        for _ in 0..nt {
            let inside = match r.u8()? {
                0 => false,
                1 => true,
                _ => return Err(SnapshotError::Corrupt),
            };
            let fired = r.f32s()?;
            // Firing times are finite, in order, from 0 to the clock, once for a one-shot.
            let now = self.time_of(substep_index);
            let once = self.triggers.get(triggers.len()).is_some_and(|t| t.once);
            if fired.iter().any(|t| !t.is_finite() || *t < 0.0 || *t > now * (1.0 + 1e-6) + 1e-6)
                || fired.windows(2).any(|w| w[1] < w[0])
                || (once && fired.len() > 1)
            {
                return Err(SnapshotError::Corrupt);
            }
            triggers.push(crate::trigger::TriggerState { inside, fired });
        }
        if !r.0.is_empty() {
            return Err(SnapshotError::Truncated);
        }
        // Into copies first: a state that does not fit leaves the system as it was.
        let mut restored = self.interactions.clone();
        for (i, state) in restored.iter_mut().zip(&interaction_states) {
            i.restore_state(state).map_err(SnapshotError::Mismatch)?;
        }
        self.interactions = restored;
        let verlet = match verlet {
            None => crate::staged::VerletForces::default(),
            Some((index, accel, accel64, energies)) => {
                // Kept forces belong to the plan of the sub-step that computed them.
                self.plan_forces(self.time_of(index.saturating_sub(1)));
                let mut plan_key = crate::staged::PlanKey::default();
                plan_key.record(self);
                crate::staged::VerletForces {
                    accel,
                    accel64,
                    energies,
                    valid_at: Some((index, particles.version())),
                    plan_key,
                }
            }
        };
        self.state = RunState {
            particles,
            emitter_states: states,
            sub_rngs,
            fire_states,
            substep_index,
            verlet,
            parked,
            triggers,
        };
        self.reapply_triggers();
        self.events.clear();
        Ok(())
    }
}

/// Bytes of one parked row at least (its fixed part), for the reader's length check.
const PARKED_ROW_BYTES: usize = 17 * 4 + 4 + 8 + 8 + 1;

fn write_parked(w: &mut Writer, row: &crate::particles::parked::Row) {
    let p = &row.p;
    let floats = [
        p.position.x,
        p.position.y,
        p.position.z,
        p.velocity.x,
        p.velocity.y,
        p.velocity.z,
        p.mass,
        p.birth,
        p.lifetime,
        p.color.x,
        p.color.y,
        p.color.z,
        p.color.w,
        p.size,
        p.rotation,
        p.spin,
        row.since,
    ];
    floats.iter().for_each(|x| w.u32(x.to_bits()));
    w.u32(p.tag);
    w.u64(row.id);
    w.u64(row.parent);
    w.u8(u8::from(row.base.is_some()) | (u8::from(row.precise.is_some()) << 1));
    if let Some((c, s)) = row.base {
        [c.x, c.y, c.z, c.w, s].iter().for_each(|x| w.u32(x.to_bits()));
    }
    if let Some((x, v, m)) = row.precise {
        [x.x, x.y, x.z, v.x, v.y, v.z, m].iter().for_each(|x| w.u64(x.to_bits()));
    }
}

fn read_parked(r: &mut Reader<'_>) -> Result<crate::particles::parked::Row, SnapshotError> {
    let mut f = [0f32; 17];
    for x in &mut f {
        *x = f32::from_bits(r.u32()?);
    }
    let (tag, id, parent, flags) = (r.u32()?, r.u64()?, r.u64()?, r.u8()?);
    if flags > 3 {
        return Err(SnapshotError::Corrupt);
    }
    let base = if flags & 1 == 1 {
        let mut b = [0f32; 5];
        for x in &mut b {
            *x = f32::from_bits(r.u32()?);
        }
        Some((Vec4::new(b[0], b[1], b[2], b[3]), b[4]))
    } else {
        None
    };
    let precise = if flags & 2 == 2 {
        let mut d = [0f64; 7];
        for x in &mut d {
            *x = f64::from_bits(r.u64()?);
        }
        Some((DVec3::new(d[0], d[1], d[2]), DVec3::new(d[3], d[4], d[5]), d[6]))
    } else {
        None
    };
    Ok(crate::particles::parked::Row {
        p: crate::particles::NewParticle {
            position: Vec3::new(f[0], f[1], f[2]),
            velocity: Vec3::new(f[3], f[4], f[5]),
            mass: f[6],
            birth: f[7],
            lifetime: f[8],
            color: Vec4::new(f[9], f[10], f[11], f[12]),
            size: f[13],
            rotation: f[14],
            spin: f[15],
            tag,
        },
        id,
        base,
        parent,
        precise,
        since: f[16],
    })
}

/// A column handed to the snapshot writer.
pub(crate) enum Column<'a> {
    U64(&'a [u64]),
    U32(&'a [u32]),
    F32(&'a [f32]),
    V3(&'a [Vec3]),
    V4(&'a [Vec4]),
    D3(&'a [DVec3]),
    F64(&'a [f64]),
}

impl Particles {
    fn write_snapshot(&self, out: &mut dyn FnMut(u8, Column<'_>)) {
        let (pos, vel, force, mass, birth, life, color, size, rot, spin, tag, id) = self.all_columns();
        out(1, Column::U64(&[self.capacity() as u64, self.next_id(), self.earliest_death_bits()]));
        out(2, Column::V3(pos));
        out(3, Column::V3(vel));
        out(4, Column::V3(force));
        out(5, Column::F32(mass));
        out(6, Column::F32(birth));
        out(7, Column::F32(life));
        out(8, Column::V4(color));
        out(9, Column::F32(size));
        out(10, Column::F32(rot));
        out(11, Column::F32(spin));
        out(12, Column::U32(tag));
        out(13, Column::U64(id));
        if let (Some(c), Some(s)) = (self.base_colors(), self.base_sizes()) {
            out(14, Column::V4(c));
            out(15, Column::F32(s));
        }
        if let Some((k, head, hist)) = self.history_parts() {
            out(16, Column::U64(&[k as u64, head as u64]));
            out(17, Column::V3(hist));
        }
        if let Some(par) = self.parent_column() {
            out(18, Column::U64(par));
        }
        if let Some((pos, vel, mass)) = self.precise_parts() {
            out(19, Column::D3(pos));
            out(20, Column::D3(vel));
            out(21, Column::F64(mass));
        }
    }

    fn read_snapshot(r: &mut Reader<'_>, capacity: usize) -> Result<Particles, SnapshotError> {
        let mut p = Particles::with_capacity(capacity);
        let mut parts = crate::particles::SnapshotParts::default();
        loop {
            let kind = r.u8()?;
            match kind {
                0xFF => break,
                1 | 13 | 16 | 18 => {
                    let n = r.len(8)?;
                    let v: Vec<u64> = (0..n).map(|_| r.u64()).collect::<Result<_, _>>()?;
                    match kind {
                        1 => parts.header = v,
                        13 => parts.id = v,
                        16 => parts.history_header = v,
                        _ => parts.parent = Some(v),
                    }
                }
                12 => {
                    let n = r.len(4)?;
                    parts.tag = (0..n).map(|_| r.u32()).collect::<Result<_, _>>()?;
                }
                2 => parts.pos = r.v3s()?,
                3 => parts.vel = r.v3s()?,
                4 => parts.force = r.v3s()?,
                17 => parts.history = Some(r.v3s()?),
                8 => parts.color = r.v4s()?,
                14 => parts.base_color = Some(r.v4s()?),
                5 => parts.mass = r.f32s()?,
                6 => parts.birth = r.f32s()?,
                7 => parts.lifetime = r.f32s()?,
                9 => parts.size = r.f32s()?,
                10 => parts.rotation = r.f32s()?,
                11 => parts.spin = r.f32s()?,
                15 => parts.base_size = Some(r.f32s()?),
                19 => parts.precise.get_or_insert_with(Default::default).0 = r.d3s()?,
                20 => parts.precise.get_or_insert_with(Default::default).1 = r.d3s()?,
                21 => parts.precise.get_or_insert_with(Default::default).2 = r.f64s()?,
                other => return Err(SnapshotError::Mismatch(format!("unknown column kind {other}"))),
            }
        }
        p.restore_parts(parts).map_err(SnapshotError::Mismatch)?;
        Ok(p)
    }
}
