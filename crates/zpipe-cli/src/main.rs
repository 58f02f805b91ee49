//! `zpipe`: render scenes and meshes to PNG, and time the pipeline.
//!
//! Exit codes: 0 success, 1 runtime failure (I/O, bad mesh, bad scene), 2 usage error.

mod args;
mod input;
mod render;
mod report;
mod view;

use std::process::ExitCode;

use clap::Parser;

use crate::args::{Cli, Command, RenderArgs};

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Some(Command::Render(args)) => render::run(&args),
        Some(Command::View(args)) => view::run(&args),
        None => render::run(&RenderArgs::default_render()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("zpipe: error: {message}");
            ExitCode::FAILURE
        }
    }
}

impl RenderArgs {
    /// `zpipe` alone means `zpipe render` with every default.
    fn default_render() -> Self {
        match Cli::parse_from(["zpipe", "render"]).command {
            Some(Command::Render(args)) => args,
            _ => unreachable!("the arguments name the render command"),
        }
    }
}
