"""The bottom layer: files written atomically (`atomic`) and YAML read with line numbers, so that
every problem of a user's file is reported as file:line:column (`yamlread`)."""
