! The smallest real Fortran user of an installed tetmesh: one tet from the solver's arrays
! (index base 1), its cost, its arrays back with the 0.2 capacities, the version check.
! Built twice by tests/install_consume_test.sh (find_package and pkg-config). Exit 0 = ok.
program consumer_fortran
  use, intrinsic :: iso_c_binding
  use tetmesh
  implicit none

  type(tetmesh_mesh) :: mesh
  real(c_double) :: xyz(3, 4), xyz_back(3, 4), per_tet(1), max_cost
  integer(c_int32_t) :: tet(4, 1), tet_back(4, 1)
  integer(c_int64_t) :: nnodes, ntets

  xyz = reshape([0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1], [3, 4])
  tet(:, 1) = [1, 2, 3, 4]
  ! Pre-1.0 every minor release may change the ABI: the module and the library must agree.
  if (tetmesh_version() /= TETMESH_VERSION_NUMBER) then
    print '(a,i0,a,i0)', "consumer_fortran: tetmesh_version() = ", tetmesh_version(), &
        ", module ", TETMESH_VERSION_NUMBER
    error stop 1
  end if
  call tetmesh_create(mesh, 4_c_int64_t, xyz, 1_c_int64_t, tet)  ! stops on error
  call tetmesh_cost(mesh, max_cost, per_tet)
  ! The right-angle corner tet: c_W = 0.18350342.
  if (abs(max_cost - 0.18350342_c_double) > 1e-7_c_double .or. per_tet(1) /= max_cost) then
    print '(a,2es16.8)', "consumer_fortran: cost ", max_cost, per_tet(1)
    error stop 1
  end if
  call tetmesh_get_sizes(mesh, nnodes, ntets)
  call tetmesh_get_nodes(mesh, xyz_back)
  call tetmesh_get_tets(mesh, tet_back)
  call tetmesh_destroy(mesh)
  if (nnodes /= 4 .or. ntets /= 1 .or. any(xyz_back /= xyz) .or. any(tet_back /= tet)) then
    print '(a)', "consumer_fortran: the arrays back differ"
    error stop 1
  end if
  print '(3a,f11.8,a)', "consumer_fortran: tetmesh ", TETMESH_VERSION_STRING, &
      ", one tet, cost ", max_cost, ": ok"
end program consumer_fortran
