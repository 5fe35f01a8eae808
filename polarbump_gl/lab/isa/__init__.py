"""Every method variant compiled to AMD GPU code by Mesa's RADV/ACO on a null device, with ACO's statistics."""
