# expect: expected a mapping
This is a scenario. Three quad-rotors fly in a delta.
