# Board images. Filled in per board in targets/<board>/.
