mpc render other.json -o out.dot --format json
