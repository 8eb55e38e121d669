# placeholder until the composition core lands
