//! `zpipe`: render scenes and meshes to PNG, animate them, and time the pipeline.
//!
//! Exit codes: 0 success, 1 runtime failure (I/O, bad mesh, bad scene), 2 usage error.

mod animate;
mod args;
mod input;
mod pool;
mod render;
mod report;
mod view;

use std::process::ExitCode;

use clap::Parser;

use crate::animate::Failure;
use crate::args::{Cli, Command, RenderArgs};

/// The exit code of a usage error, as clap's own.
const USAGE: u8 = 2;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Some(Command::Render(args)) => render::run(&args).map_err(Failure::Runtime),
        Some(Command::View(args)) => view::run(&args).map_err(Failure::Runtime),
        Some(Command::Animate(args)) => animate::run(&args),
        None => render::run(&RenderArgs::default_render()).map_err(Failure::Runtime),
    };
    let (message, code) = match result {
        Ok(()) => return ExitCode::SUCCESS,
        Err(Failure::Usage(message)) => (message, ExitCode::from(USAGE)),
        Err(Failure::Runtime(message)) => (message, ExitCode::FAILURE),
    };
    eprintln!("zpipe: error: {message}");
    code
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
