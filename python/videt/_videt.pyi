stub later
