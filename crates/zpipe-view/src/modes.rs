//! The rendering modes the keyboard switches, and what each key does.

use minifb::Key;
use zpipe::{CullMode, Frequency, Scene, ShaderKind, Visibility};

/// Samples per pixel when M turns multisampling on (llvmpipe's 4x pattern).
pub const MSAA_SAMPLES: u32 = 4;

/// Degrees one press of A or D turns the model about the vertical axis (GAMES101's step).
pub const SPIN_STEP_DEGREES: f64 = 10.0;

/// The render settings the viewer's keys switch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Modes {
    /// Surface shader.
    pub shader: ShaderKind,
    /// Shading frequency.
    pub frequency: Frequency,
    /// Hidden-surface removal.
    pub visibility: Visibility,
    /// Face culling.
    pub cull: CullMode,
    /// Coverage samples per pixel (1: no multisampling).
    pub samples: u32,
    /// The wireframe overlay (drawn over every shader but the wireframe one).
    pub wireframe: bool,
}

impl Modes {
    /// The modes a scene starts with.
    #[must_use]
    pub fn of(scene: &Scene) -> Self {
        let render = &scene.render;
        Self {
            shader: render.shader,
            frequency: render.frequency,
            visibility: render.visibility,
            cull: render.cull,
            samples: scene.image.samples,
            wireframe: render.wireframe,
        }
    }

    /// Sets these modes in `scene`. The wireframe shader draws only edges, so the overlay,
    /// which draws on a shaded surface, waits until another shader is picked.
    pub fn apply_to(self, scene: &mut Scene) {
        let render = &mut scene.render;
        (render.shader, render.frequency, render.visibility, render.cull) =
            (self.shader, self.frequency, self.visibility, self.cull);
        render.wireframe = self.overlay();
        scene.image.samples = self.samples;
    }

    /// Whether the wireframe overlay is drawn.
    fn overlay(self) -> bool {
        self.wireframe && self.shader != ShaderKind::Wireframe
    }

    /// The modes after `action`; actions that are not mode switches leave them as they are.
    #[must_use]
    pub fn after(self, action: Action) -> Self {
        match action {
            Action::Shader(shader) => Self { shader, ..self },
            Action::NextFrequency => Self { frequency: next(Frequency::NAMES, self.frequency), ..self },
            Action::NextVisibility => Self { visibility: next(Visibility::NAMES, self.visibility), ..self },
            Action::NextCull => Self { cull: next(CullMode::NAMES, self.cull), ..self },
            Action::ToggleMsaa => Self { samples: if self.samples > 1 { 1 } else { MSAA_SAMPLES }, ..self },
            Action::ToggleWireframe => Self { wireframe: !self.wireframe, ..self },
            _ => self,
        }
    }

    /// The modes by name, for the status line.
    #[must_use]
    pub fn describe(self) -> String {
        let msaa = if self.samples > 1 { format!("{}x", self.samples) } else { "off".into() };
        let (shader, frequency, visibility) = (self.shader.name(), self.frequency.name(), self.visibility.name());
        let wire = if self.overlay() { " +wire" } else { "" };
        format!("{shader}{wire} {frequency} {visibility} cull:{} msaa:{msaa}", self.cull.name())
    }
}

/// What a key press asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// Switch to this shader.
    Shader(ShaderKind),
    /// The next shading frequency (flat → gouraud → phong → flat).
    NextFrequency,
    /// The next visibility mode (z-buffer ↔ painter).
    NextVisibility,
    /// The next culling mode (none → back → front → none).
    NextCull,
    /// Multisampling off (1 sample) or on ([`MSAA_SAMPLES`]).
    ToggleMsaa,
    /// The wireframe overlay on or off.
    ToggleWireframe,
    /// Turn the model counter-clockwise about the vertical axis (seen from above).
    SpinLeft,
    /// Turn the model clockwise about the vertical axis.
    SpinRight,
    /// Back to the scene's camera and the model unturned.
    Reset,
    /// Write the current view as a PNG.
    Screenshot,
    /// Write the current view as a scene file (and print its camera).
    SaveScene,
    /// Close the viewer.
    Quit,
}

/// The number keys that pick shaders, in the order of [`ShaderKind::NAMES`].
const SHADER_KEYS: [Key; 9] =
    [Key::Key1, Key::Key2, Key::Key3, Key::Key4, Key::Key5, Key::Key6, Key::Key7, Key::Key8, Key::Key9];

/// The action bound to `key`, if any.
#[must_use]
pub fn action(key: Key) -> Option<Action> {
    if let Some(i) = SHADER_KEYS.iter().position(|&k| k == key) {
        return ShaderKind::NAMES.get(i).map(|&(_, shader)| Action::Shader(shader));
    }
    Some(match key {
        Key::F => Action::NextFrequency,
        Key::V => Action::NextVisibility,
        Key::C => Action::NextCull,
        Key::M => Action::ToggleMsaa,
        Key::W => Action::ToggleWireframe,
        Key::A => Action::SpinLeft,
        Key::D => Action::SpinRight,
        Key::R => Action::Reset,
        Key::S => Action::Screenshot,
        Key::P => Action::SaveScene,
        Key::Escape | Key::Q => Action::Quit,
        _ => return None,
    })
}

/// The keys, one line, for the terminal when the viewer starts.
#[must_use]
pub fn help() -> String {
    let shaders: Vec<String> =
        ShaderKind::NAMES.iter().enumerate().map(|(i, (name, _))| format!("{} {name}", i + 1)).collect();
    format!(
        "keys: {}, F frequency, V visibility, C culling, M MSAA, W wireframe overlay, A/D turn model, R reset, S screenshot, P save scene, \
         Q/Esc quit; mouse: left drag orbit, right drag pan, wheel zoom",
        shaders.join(", ")
    )
}

/// The value after `current` in `table`, wrapping around.
fn next<T: Copy + PartialEq>(table: &[(&str, T)], current: T) -> T {
    let i = table.iter().position(|&(_, v)| v == current).unwrap_or(0);
    table[(i + 1) % table.len()].1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn number_keys_pick_the_shaders_in_table_order() {
        for (i, &(_, shader)) in ShaderKind::NAMES.iter().enumerate() {
            assert_eq!(action(SHADER_KEYS[i]), Some(Action::Shader(shader)));
        }
        if let Some(&past) = SHADER_KEYS.get(ShaderKind::NAMES.len()) {
            assert_eq!(action(past), None, "a number past the table does nothing");
        }
        assert_eq!(action(Key::X), None);
    }

    #[test]
    fn cycling_visits_every_value_and_wraps() {
        let mut modes = Modes::of(&Scene::new(Vec::new()));
        let mut seen = vec![modes.frequency];
        for _ in 0..Frequency::NAMES.len() {
            modes = modes.after(action(Key::F).expect("F is bound"));
            seen.push(modes.frequency);
        }
        assert_eq!(seen, [Frequency::Phong, Frequency::Flat, Frequency::Gouraud, Frequency::Phong]);
        let culled = modes.after(Action::NextCull).after(Action::NextCull);
        assert_eq!(culled.cull, CullMode::Front);
        assert_eq!(modes.after(Action::NextVisibility).visibility, Visibility::Painter);
        assert_eq!(modes.after(Action::SpinLeft), modes, "not a mode switch");
        let msaa = modes.after(action(Key::M).expect("M is bound"));
        assert_eq!((msaa.samples, msaa.after(Action::ToggleMsaa).samples), (MSAA_SAMPLES, 1));
        assert_eq!(Modes { samples: 16, ..modes }.after(Action::ToggleMsaa).samples, 1);
        let wire = modes.after(action(Key::W).expect("W is bound"));
        assert!(wire.wireframe && !wire.after(Action::ToggleWireframe).wireframe);
    }

    #[test]
    fn the_overlay_waits_while_the_wireframe_shader_is_picked() {
        let mut scene = Scene::new(Vec::new());
        let modes = Modes { wireframe: true, ..Modes::of(&scene) };
        modes.apply_to(&mut scene);
        assert!(scene.render.wireframe);
        assert!(modes.describe().starts_with("blinn-phong +wire "), "{}", modes.describe());
        let bare = modes.after(Action::Shader(ShaderKind::Wireframe));
        bare.apply_to(&mut scene);
        assert!(!scene.render.wireframe, "the renderer refuses the overlay over the wireframe shader");
        assert!(bare.describe().starts_with("wireframe phong "), "{}", bare.describe());
        assert!(bare.after(Action::Shader(ShaderKind::Unlit)).wireframe, "and draws it again after");
    }

    #[test]
    fn the_other_keys() {
        let bound = [
            (Key::A, Action::SpinLeft),
            (Key::D, Action::SpinRight),
            (Key::R, Action::Reset),
            (Key::S, Action::Screenshot),
            (Key::P, Action::SaveScene),
            (Key::Escape, Action::Quit),
        ];
        for (key, expected) in bound {
            assert_eq!(action(key), Some(expected), "{key:?}");
        }
    }

    #[test]
    fn modes_round_trip_through_a_scene() {
        let modes = Modes {
            shader: ShaderKind::Depth,
            frequency: Frequency::Flat,
            visibility: Visibility::Painter,
            cull: CullMode::Back,
            samples: 8,
            wireframe: true,
        };
        let mut scene = Scene::new(Vec::new());
        modes.apply_to(&mut scene);
        assert_eq!(Modes::of(&scene), modes);
        assert_eq!(modes.describe(), "depth +wire flat painter cull:back msaa:8x");
        assert!(Modes { samples: 1, ..modes }.describe().ends_with("msaa:off"));
    }
}
