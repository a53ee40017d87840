"""Result files: HDF5 per case (the contract in the README, "Result files"), written atomically."""
