a: *nothing
