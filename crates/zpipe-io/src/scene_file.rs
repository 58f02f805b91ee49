pub fn load_scene() {}
