//! Pure conversions between Vulkan values and ours: no Vulkan calls, unit-tested.

use ash::vk;

/// `major.minor.patch` of a Vulkan API version number.
pub fn api_version_string(v: u32) -> String {
    format!(
        "{}.{}.{}",
        vk::api_version_major(v),
        vk::api_version_minor(v),
        vk::api_version_patch(v)
    )
}

/// The name `vkcurves info` prints for a device type.
pub fn device_type_name(t: vk::PhysicalDeviceType) -> &'static str {
    match t {
        vk::PhysicalDeviceType::DISCRETE_GPU => "discrete GPU",
        vk::PhysicalDeviceType::INTEGRATED_GPU => "integrated GPU",
        vk::PhysicalDeviceType::VIRTUAL_GPU => "virtual GPU",
        vk::PhysicalDeviceType::CPU => "CPU (software)",
        _ => "other",
    }
}

/// Preference when no device is named: discrete, then integrated, then anything else.
pub fn device_type_rank(t: vk::PhysicalDeviceType) -> u32 {
    match t {
        vk::PhysicalDeviceType::DISCRETE_GPU => 0,
        vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
        vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
        vk::PhysicalDeviceType::CPU => 3,
        _ => 4,
    }
}

/// MSAA sample count as Vulkan flags; `None` for a count Vulkan does not have.
pub fn sample_count_flags(samples: u32) -> Option<vk::SampleCountFlags> {
    Some(match samples {
        1 => vk::SampleCountFlags::TYPE_1,
        2 => vk::SampleCountFlags::TYPE_2,
        4 => vk::SampleCountFlags::TYPE_4,
        8 => vk::SampleCountFlags::TYPE_8,
        16 => vk::SampleCountFlags::TYPE_16,
        _ => return None,
    })
}

/// An on/off environment value: `1`/`true`/`yes` on; empty, `0`/`false`/`no` off (any case).
pub fn parse_switch(value: &str) -> Option<bool> {
    match value.trim().to_ascii_lowercase().as_str() {
        "1" | "true" | "yes" | "on" => Some(true),
        "" | "0" | "false" | "no" | "off" => Some(false),
        _ => None,
    }
}

/// Bytes per texel of the formats vkcurves reads as texel buffers.
pub fn texel_bytes(format: vk::Format) -> Option<u64> {
    Some(match format {
        vk::Format::R32_UINT | vk::Format::R32_SFLOAT => 4,
        vk::Format::R32G32_UINT | vk::Format::R32G32_SFLOAT => 8,
        vk::Format::R32G32B32A32_UINT | vk::Format::R32G32B32A32_SFLOAT => 16,
        _ => return None,
    })
}

/// Sample counts in a flags value, ascending.
pub fn sample_counts(flags: vk::SampleCountFlags) -> Vec<u32> {
    [1, 2, 4, 8, 16, 32, 64]
        .into_iter()
        .filter(|&n| sample_count_flags(n).is_some_and(|f| flags.contains(f)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn versions_and_samples() {
        assert_eq!(
            api_version_string(vk::make_api_version(0, 1, 3, 230)),
            "1.3.230"
        );
        assert_eq!(sample_count_flags(4), Some(vk::SampleCountFlags::TYPE_4));
        assert_eq!(sample_count_flags(3), None);
        let f = vk::SampleCountFlags::TYPE_1 | vk::SampleCountFlags::TYPE_4;
        assert_eq!(sample_counts(f), vec![1, 4]);
        assert_eq!(texel_bytes(vk::Format::R32G32_UINT), Some(8));
        assert_eq!(parse_switch("Yes"), Some(true));
        assert_eq!(parse_switch(""), Some(false));
        assert_eq!(parse_switch("0"), Some(false));
        assert_eq!(parse_switch("maybe"), None);
        assert_eq!(texel_bytes(vk::Format::R8G8B8A8_UNORM), None);
        assert!(
            device_type_rank(vk::PhysicalDeviceType::DISCRETE_GPU)
                < device_type_rank(vk::PhysicalDeviceType::CPU)
        );
    }
}
