//! stub
use clap::Args;
#[derive(Args, Debug)]
pub struct SpectrumArgs {}
#[derive(Args, Debug)]
pub struct ResponseArgs {}
pub fn run_spectrum(_a: SpectrumArgs) -> anyhow::Result<()> {
    Ok(())
}
pub fn run_response(_a: ResponseArgs) -> anyhow::Result<()> {
    Ok(())
}
