//! Scene-file errors: unknown keys, wrong types, values out of range, missing meshes — each
//! with the exact message and where it points.

use super::*;

#[test]
fn unknown_keys_and_tables_list_the_allowed_keys() {
    let obj = "[[object]]\nmesh = \"builtin:cube\"";
    check_errors(&[
        ("foo = 1", "top level: unknown key \"foo\" (allowed: image, camera, render, light, object, animation)"),
        ("[foo]", "top level: unknown table \"foo\" (allowed: image, camera, render, light, object, animation)"),
        ("[image]\ndepth = 8", "[image]: unknown key \"depth\" (allowed: width, height, samples, background)"),
        ("[camera]\nzoom = 2", "[camera]: unknown key \"zoom\" (allowed: eye, target, up, fov_y, near, far)"),
        (
            "[render]\nshadows = true",
            "[render]: unknown key \"shadows\" (allowed: visibility, shader, frequency, cull, lighting, \
             ambient, ambient_per_light, output, antialias, wireframe, wireframe_color)",
        ),
        ("[[light]]\ncolor = 1", "[[light]] #1: unknown key \"color\" (allowed: type, position, direction, intensity)"),
        (
            &format!("{obj}\ncolor = 1"),
            "[[object]] #1: unknown key \"color\" (allowed: mesh, scale, rotate, translate, normals, material)",
        ),
        (
            &format!("{obj}\n[object.texture]"),
            "[[object]] #1: unknown table \"texture\" (allowed: mesh, scale, rotate, translate, normals, material)",
        ),
        (
            &format!("{obj}\nrotate = {{ angle = 9 }}"),
            "[[object]] #1.rotate: unknown key \"angle\" (allowed: axis, degrees)",
        ),
        (
            &format!("{obj}\n[object.material]\nroughness = 1"),
            "[[object]] #1.material: unknown key \"roughness\" (allowed: ka, kd, ks, shininess, texture, height_map, \
             normal_map, filter, wrap, texture_encoding)",
        ),
    ]);
}

#[test]
fn wrong_types_say_what_was_found() {
    let obj = "[[object]]\nmesh = \"builtin:cube\"";
    check_errors(&[
        ("image = 5", "[image]: expected a table, got an integer (5)"),
        ("[[camera]]", "[camera]: expected a table, got an array of 1 element"),
        ("[image]\nwidth = 700.5", "[image].width: expected an integer, got a float (700.5)"),
        ("[image]\nwidth = 700.0", "[image].width: expected an integer, got a float (700.0)"),
        ("[image]\nheight = \"700\"", "[image].height: expected an integer, got \"700\""),
        ("[image]\nsamples = true", "[image].samples: expected an integer, got a boolean (true)"),
        ("[camera]\nfov_y = true", "[camera].fov_y: expected a number, got a boolean (true)"),
        ("[camera]\neye = [0, false, 10]", "[camera].eye[1]: expected a number, got a boolean (false)"),
        ("[camera]\nnear = 1979-05-27", "[camera].near: expected a number, got a date-time (1979-05-27)"),
        ("[camera]\ntarget = \"origin\"", "[camera].target: expected an array of 3 numbers, got \"origin\""),
        ("[render]\nambient_per_light = 1", "[render].ambient_per_light: expected true or false, got an integer (1)"),
        ("[render]\nwireframe = \"yes\"", "[render].wireframe: expected true or false, got \"yes\""),
        (
            "[render]\nwireframe_color = \"red\"",
            "[render].wireframe_color: expected an array of 3 numbers, got \"red\"",
        ),
        ("[render]\ncull = 1", "[render].cull: expected one of \"none\", \"back\", \"front\", got an integer (1)"),
        (
            "[render]\nshader = \"phong\"",
            "[render].shader: expected one of \"blinn-phong\", \"normal\", \"depth\", \"unlit\", \"wireframe\", \
             \"texture\", \"bump\", \"displacement\", \"normal-map\", got \"phong\"",
        ),
        (
            "[render]\nvisibility = \"painters\"",
            "[render].visibility: expected one of \"z-buffer\", \"painter\", got \"painters\"",
        ),
        (
            "[render]\nfrequency = \"smooth\"",
            "[render].frequency: expected one of \"flat\", \"gouraud\", \"phong\", got \"smooth\"",
        ),
        ("[render]\nlighting = \"view\"", "[render].lighting: expected one of \"world\", \"games101\", got \"view\""),
        ("[render]\noutput = \"gamma\"", "[render].output: expected one of \"linear\", \"srgb\", got \"gamma\""),
        (
            &format!("{obj}\nnormals = \"vertex\""),
            "[[object]] #1.normals: expected one of \"auto\", \"file\", \"face\", \"smooth\", got \"vertex\"",
        ),
        (
            &format!("{obj}\nscale = \"big\""),
            "[[object]] #1.scale: expected a number or an array of 3 numbers, got \"big\"",
        ),
        (
            &format!("{obj}\nscale = true"),
            "[[object]] #1.scale: expected a number or an array of 3 numbers, got a boolean (true)",
        ),
        (&format!("{obj}\nrotate = 90"), "[[object]] #1.rotate: expected a table, got an integer (90)"),
        (
            &format!("{obj}\nrotate = {{ degrees = \"90\" }}"),
            "[[object]] #1.rotate.degrees: expected a number, got \"90\"",
        ),
        (&format!("{obj}\nmaterial = [1]"), "[[object]] #1.material: expected a table, got an array of 1 element"),
        (
            &format!("{obj}\nmaterial = {{ kd = 0.5 }}"),
            "[[object]] #1.material.kd: expected an array of 3 numbers, got a float (0.5)",
        ),
    ]);
}

#[test]
fn numbers_must_be_finite_and_fit_in_an_f32() {
    check_errors(&[
        ("[camera]\nfov_y = nan", "[camera].fov_y: must be finite, got nan"),
        ("[camera]\neye = [inf, 0, 10]", "[camera].eye[0]: must be finite, got inf"),
        (
            "[[object]]\nmesh = \"builtin:cube\"\ntranslate = [0, -inf, 0]",
            "[[object]] #1.translate[1]: must be finite, got -inf",
        ),
        (
            "[[light]]\nintensity = [1e39, 1, 1]",
            "[[light]] #1.intensity[0]: too large for a 32-bit float (at most 3.4e38), got 1e39",
        ),
    ]);
}

#[test]
fn out_of_range_values_say_the_range() {
    let obj = "[[object]]\nmesh = \"builtin:cube\"";
    check_errors(&[
        ("[image]\nwidth = 0", "[image].width: expected an integer in 1..=16384, got 0"),
        ("[image]\nwidth = -700", "[image].width: expected an integer in 1..=16384, got -700"),
        ("[image]\nheight = 16385", "[image].height: expected an integer in 1..=16384, got 16385"),
        ("[image]\nsamples = 3", "[image].samples: must be 1, 2, 4, 8 or 16, got 3"),
        ("[image]\nsamples = 0", "[image].samples: must be 1, 2, 4, 8 or 16, got 0"),
        ("[image]\nsamples = 32", "[image].samples: must be 1, 2, 4, 8 or 16, got 32"),
        ("[image]\nbackground = [0, 1.5, 0]", "[image].background[1]: expected a number in [0, 1], got 1.5"),
        ("[image]\nbackground = [-0.1, 0, 0]", "[image].background[0]: expected a number in [0, 1], got -0.1"),
        ("[camera]\nfov_y = 200", "[camera].fov_y: expected a number in (0, 180), got 200"),
        ("[camera]\nfov_y = 180.0", "[camera].fov_y: expected a number in (0, 180), got 180"),
        ("[camera]\nfov_y = 0", "[camera].fov_y: expected a number in (0, 180), got 0"),
        ("[camera]\nnear = 0", "[camera].near: expected a number > 0, got 0"),
        ("[camera]\nnear = -1.5", "[camera].near: expected a number > 0, got -1.5"),
        ("[camera]\nfar = 0.05", "[camera].far: expected a number greater than near (0.1), got 0.05"),
        ("[camera]\nfar = 0.1", "[camera].far: expected a number greater than near (0.1), got 0.1"),
        ("[camera]\nnear = 2\nfar = 1", "[camera].far: expected a number greater than near (2), got 1"),
        ("[camera]\nnear = 100", "[camera]: far (50) must be greater than near (100)"),
        ("[render]\nambient = [-1, 0, 0]", "[render].ambient[0]: expected a number >= 0, got -1"),
        ("[render]\nwireframe_color = [0, 0, 2]", "[render].wireframe_color[2]: expected a number in [0, 1], got 2"),
        (
            "[[light]]\n[[light]]\nintensity = [1, 1, -0.5]",
            "[[light]] #2.intensity[2]: expected a number >= 0, got -0.5",
        ),
        (&format!("{obj}\nmaterial.ka = [-1, 0, 0]"), "[[object]] #1.material.ka[0]: expected a number >= 0, got -1"),
        (&format!("{obj}\nmaterial.ks = [0, 0, -1]"), "[[object]] #1.material.ks[2]: expected a number >= 0, got -1"),
        (&format!("{obj}\nmaterial.shininess = 0"), "[[object]] #1.material.shininess: expected a number > 0, got 0"),
        (
            &format!("{CUBE}{CUBE}{obj}\n[object.material]\nkd = [0, -0.25, 0]"),
            "[[object]] #3.material.kd[1]: expected a number >= 0, got -0.25",
        ),
        (&format!("{obj}\nscale = 0"), "[[object]] #1.scale: expected a non-zero number, got 0"),
        (&format!("{obj}\nscale = [1, 0.0, 1]"), "[[object]] #1.scale[1]: expected a non-zero number, got 0"),
        (
            &format!("{obj}\nrotate.axis = [0, 0, 0]"),
            "[[object]] #1.rotate.axis: expected a non-zero axis, got [0, 0, 0]",
        ),
    ]);
}

#[test]
fn arrays_must_have_3_elements() {
    check_errors(&[
        ("[camera]\neye = [0, 0]", "[camera].eye: expected an array of 3 numbers, got an array of 2 elements"),
        ("[camera]\nup = [0, 1, 0, 0]", "[camera].up: expected an array of 3 numbers, got an array of 4 elements"),
        ("[image]\nbackground = []", "[image].background: expected an array of 3 numbers, got an array of 0 elements"),
        (
            "[[object]]\nmesh = \"builtin:cube\"\ntranslate = [1]",
            "[[object]] #1.translate: expected an array of 3 numbers, got an array of 1 element",
        ),
    ]);
}

#[test]
fn the_wireframe_overlay_needs_a_shaded_surface() {
    check_errors(&[(
        "[render]\nshader = \"wireframe\"\nwireframe = true",
        "[render].wireframe: the overlay draws on a shaded surface, and shader \"wireframe\" draws only edges",
    )]);
    let colour_alone = parse(&format!("[render]\nwireframe_color = [1, 1, 1]\n{CUBE}")).unwrap();
    assert!(!colour_alone.render.wireframe, "a colour alone sets the colour, for --wireframe, and no overlay");
    assert_eq!(colour_alone.render.wireframe_color, Vec3::ONE);
}

#[test]
fn the_camera_must_see_something() {
    check_errors(&[
        ("[camera]\neye = [1, 2, 3]\ntarget = [1, 2, 3]", "[camera]: eye and target are the same point [1, 2, 3]"),
        (
            "[camera]\nup = [0, 0, 1]",
            "[camera]: up [0, 0, 1] is zero or parallel to the view direction target - eye = [0, 0, -10]",
        ),
        (
            "[camera]\nup = [0, 0, 0]",
            "[camera]: up [0, 0, 0] is zero or parallel to the view direction target - eye = [0, 0, -10]",
        ),
    ]);
}

#[test]
fn lights_are_an_array_of_at_most_256_tables() {
    let most = "[[light]]\n".repeat(MAX_LIGHTS);
    assert_eq!(parse(&format!("{most}{CUBE}")).unwrap().lights.len(), MAX_LIGHTS);
    check_errors(&[
        (&format!("{most}[[light]]"), "[[light]]: expected at most 256 tables, got 257"),
        ("[light]\nposition = [0, 0, 0]", "[[light]]: write [[light]] (an array of tables), not [light]"),
        ("light = 3", "[[light]]: expected an array of tables, got an integer (3)"),
        ("light = [1]", "[[light]] #1: expected a table, got an integer (1)"),
    ]);
}

#[test]
fn every_object_names_an_existing_mesh() {
    let none = "scene.toml: [[object]]: a scene needs at least one [[object]] with a mesh";
    assert_eq!(error(""), none);
    assert_eq!(error("object = []"), none);
    assert_eq!(
        error("[object]\nmesh = \"builtin:cube\""),
        "scene.toml: [[object]]: write [[object]] (an array of tables), not [object]"
    );
    let missing = "missing (every object names its mesh: an OBJ path or builtin:NAME)";
    let string = "expected a non-empty string (an OBJ path or builtin:NAME)";
    check_errors(&[
        ("[[object]]\nscale = 2", &format!("[[object]] #1.mesh: {missing}")),
        (&format!("{CUBE}[[object]]"), &format!("[[object]] #2.mesh: {missing}")),
        ("[[object]]\nmesh = \"\"", &format!("[[object]] #1.mesh: {string}, got \"\"")),
        ("[[object]]\nmesh = 3", &format!("[[object]] #1.mesh: {string}, got an integer (3)")),
        (
            "[[object]]\nmesh = \"builtin:teapot\"",
            "[[object]] #1.mesh: no such built-in mesh \"builtin:teapot\" (built-ins: cube, sphere, plane, spot)",
        ),
    ]);
}

#[test]
fn bad_animation_values_name_the_key() {
    check_errors(&[
        ("[animation]\nspeed = 2", "[animation]: unknown key \"speed\" (allowed: axis, orbit, angle, frames, fps)"),
        ("[animation]\naxis = [0, 0, 0]", "[animation].axis: expected a non-zero axis, got [0, 0, 0]"),
        ("[animation]\naxis = [0, 1]", "[animation].axis: expected an array of 3 numbers, got an array of 2 elements"),
        ("[animation]\nframes = 0", "[animation].frames: expected an integer in 1..=100000, got 0"),
        ("[animation]\nframes = 2.5", "[animation].frames: expected an integer, got a float (2.5)"),
        ("[animation]\nfps = 0", "[animation].fps: expected an integer in 1..=1000, got 0"),
        ("[animation]\nfps = 1001", "[animation].fps: expected an integer in 1..=1000, got 1001"),
        ("[animation]\nangle = \"90\"", "[animation].angle: expected a number, got \"90\""),
        ("[animation]\norbit = \"light\"", "[animation].orbit: expected one of \"object\", \"camera\", got \"light\""),
        ("animation = 1", "[animation]: expected a table, got an integer (1)"),
    ]);
}
