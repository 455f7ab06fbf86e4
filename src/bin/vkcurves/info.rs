//! `vkcurves info`.

use crate::io::say;
use anyhow::Result;
use vkcurves::{Context, ContextOptions};

pub(crate) fn info(options: &ContextOptions) -> Result<()> {
    let probe = Context::probe(options)?;
    say(format_args!(
        "Vulkan instance version {}",
        vkcurves::vk::conv::api_version_string(probe.instance_version)
    ))?;
    if probe.devices.is_empty() {
        say(format_args!(
            "no devices (install a driver: apt-get install -y mesa-vulkan-drivers)"
        ))?;
    }
    for d in &probe.devices {
        let chosen = if probe.chosen.as_ref().ok() == Some(&d.index) {
            "  <- chosen"
        } else {
            ""
        };
        say(format_args!(
            "{}: {} [{}], Vulkan {}, driver {} ({}){}{}",
            d.index,
            d.name,
            vkcurves::vk::conv::device_type_name(d.device_type),
            vkcurves::vk::conv::api_version_string(d.api_version),
            d.driver_name,
            d.driver_info,
            if d.usable {
                ""
            } else {
                ", unusable: needs Vulkan 1.3"
            },
            chosen
        ))?;
    }
    if let Err(e) = &probe.chosen {
        say(format_args!("no device chosen: {e}"))?;
    }
    say(format_args!(
        "choose with --device INDEX|NAME or VKCURVES_DEVICE"
    ))?;
    Ok(())
}
