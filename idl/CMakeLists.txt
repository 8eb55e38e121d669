# placeholder until the IDL library lands
