# LCM message types of package wham; lcm-gen runs at build time.
