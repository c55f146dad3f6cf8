! The adaptation wrappers of module tetmesh on a grid built here (1-based ids): tetmesh_adapt
! with a uniform, a nodal and a callback sizing, the node and tet origins of the result, size
! conformity, and errors through stat.
module adapt_test_sizes
  use, intrinsic :: iso_c_binding
  implicit none
contains
  subroutine constant_size(n, xyz, h, user_data) bind(C)
    integer(c_int64_t), value :: n
    real(c_double), intent(in) :: xyz(3, n)
    real(c_double), intent(out) :: h(n)
    type(c_ptr), value :: user_data
    h = 0.6_c_double + 0 * xyz(1, :)
    if (c_associated(user_data)) continue
  end subroutine constant_size
end module adapt_test_sizes

program adapt_test
  use, intrinsic :: iso_c_binding
  use tetmesh
  use adapt_test_sizes
  implicit none

  integer, parameter :: n = 3
  type(tetmesh_mesh) :: mesh, adapted
  type(tetmesh_sizing) :: uniform, nodal, callback, from_file
  type(tetmesh_options) :: opts
  type(tetmesh_adapt_report) :: report
  type(tetmesh_ratio_stats) :: stats
  real(c_double), allocatable :: xyz(:, :), h(:)
  integer(c_int32_t), allocatable :: tets(:, :)
  integer(c_int64_t), allocatable :: node_origin(:), tet_origin(:)
  integer(c_int64_t) :: nnodes, ntets, nout, tout
  integer :: ierr, unit, i

  call make_grid(xyz, tets)
  nnodes = size(xyz, 2, kind=c_int64_t)
  ntets = size(tets, 2, kind=c_int64_t)
  call tetmesh_create(mesh, nnodes, xyz, ntets, tets)

  ! ---- uniform size: refinement ----
  call tetmesh_sizing_create_uniform(uniform, 0.6_c_double)
  call tetmesh_adapt(mesh, uniform, adapted, report=report)
  call tetmesh_check(adapted)
  if (report%splits <= 0) call fail("no split for h = 0.6 on unit cubes")
  if (report%inverted_after /= 0) call fail("inverted tets after adapt")
  if (report%after%within <= report%before%within) call fail("conformity did not improve")
  call tetmesh_get_sizes(adapted, nout, tout)
  if (report%tets_after /= tout) call fail("report tets_after differs from the handle")
  allocate(node_origin(nout), tet_origin(tout))
  call tetmesh_get_node_origin(adapted, node_origin)
  call tetmesh_get_tet_origin(adapted, tet_origin)
  if (any(node_origin /= -1 .and. (node_origin < 1 .or. node_origin > nnodes))) &
    call fail("node origin out of range")
  if (count(node_origin == -1) == 0) call fail("no new node")
  if (any(tet_origin /= -1 .and. (tet_origin < 1 .or. tet_origin > ntets))) &
    call fail("tet origin out of range")
  call tetmesh_size_conformity(adapted, uniform, stats)
  if (abs(stats%within - report%after%within) > 1e-12_c_double) call fail("conformity differs")
  call tetmesh_get_node_origin(adapted, node_origin(1:1), stat=ierr)
  if (ierr /= TETMESH_ERROR_BUFFER_TOO_SMALL) call fail("small origin buffer not refused")
  call tetmesh_destroy(adapted)

  ! ---- nodal sizes, through an option set ----
  allocate(h(nnodes))
  h = 0.7_c_double
  call tetmesh_options_create(opts)
  call tetmesh_options_set_int(opts, "adapt_passes", 3)
  call tetmesh_options_set_real(opts, "hgrad", 1.5_c_double)
  call tetmesh_sizing_create_nodal(nodal, mesh, h(1:nnodes - 1), opts, stat=ierr)
  if (ierr /= TETMESH_ERROR_INVALID_ARGUMENT) call fail("short size array not refused")
  if (index(tetmesh_last_error(), "node count") == 0) call fail("message does not name the count")
  h(4) = -1
  call tetmesh_sizing_create_nodal(nodal, mesh, h, opts, stat=ierr)
  if (ierr /= TETMESH_ERROR_INVALID_ARGUMENT) call fail("negative size not refused")
  h(4) = 0.7_c_double
  call tetmesh_sizing_create_nodal(nodal, mesh, h, opts)
  call tetmesh_adapt(mesh, nodal, adapted, opts)
  call tetmesh_check(adapted)
  call tetmesh_destroy(adapted)

  ! ---- nodal sizes from a .sol file ----
  open (newunit=unit, file="fortran_adapt_sizes.sol", status="replace", action="write")
  write (unit, '(a)') "MeshVersionFormatted 2", "Dimension 3", "SolAtVertices"
  write (unit, *) nnodes
  write (unit, '(a)') "1 1"
  write (unit, *) (0.7_c_double, i = 1, int(nnodes))
  write (unit, '(a)') "End"
  close (unit)
  call tetmesh_sizing_create_nodal_sol(from_file, mesh, "fortran_adapt_sizes.sol", opts)
  call tetmesh_sizing_evaluate(from_file, 1_c_int64_t, xyz(:, 1:1), h(1:1))
  if (abs(h(1) - 0.7_c_double) > 1e-5_c_double) call fail(".sol sizes not read")
  call tetmesh_sizing_destroy(from_file)
  call tetmesh_sizing_create_nodal_sol(from_file, mesh, "no_such.sol", stat=ierr)
  if (ierr /= TETMESH_ERROR_IO) call fail("missing .sol not an IO error")

  ! ---- callback ----
  call tetmesh_sizing_create_callback(callback, constant_size)
  call tetmesh_adapt(mesh, callback, adapted, opts, report)
  call tetmesh_check(adapted)
  if (report%passes < 1 .or. report%passes > 3) call fail("passes outside [1, adapt_passes]")
  call tetmesh_destroy(adapted)

  call tetmesh_sizing_destroy(callback)
  call tetmesh_sizing_destroy(nodal)
  call tetmesh_sizing_destroy(uniform)
  call tetmesh_options_destroy(opts)
  call tetmesh_destroy(mesh)
  deallocate(xyz, tets, h, node_origin, tet_origin)
  write (*, '(a)') "adapt_test: ok"

contains

  ! An n^3 grid of unit cubes, 6 positive tets around each cube's main diagonal, 1-based.
  subroutine make_grid(xyz, tets)
    real(c_double), allocatable, intent(out) :: xyz(:, :)
    integer(c_int32_t), allocatable, intent(out) :: tets(:, :)
    integer :: i, j, k, p, t, a(3), v(4), corner(3), swap
    integer, parameter :: perms(3, 6) = reshape([1, 2, 3, 1, 3, 2, 2, 1, 3, 2, 3, 1, 3, 1, 2, &
                                                 3, 2, 1], [3, 6])
    real(c_double) :: d1(3), d2(3), d3(3), det
    allocate(xyz(3, (n + 1)**3), tets(4, 6 * n**3))
    do k = 0, n
      do j = 0, n
        do i = 0, n
          xyz(:, node_id(i, j, k)) = real([i, j, k], c_double)
        end do
      end do
    end do
    t = 0
    do k = 0, n - 1
      do j = 0, n - 1
        do i = 0, n - 1
          do p = 1, 6
            corner = [i, j, k]
            v(1) = node_id(corner(1), corner(2), corner(3))
            a = perms(:, p)
            corner(a(1)) = corner(a(1)) + 1
            v(2) = node_id(corner(1), corner(2), corner(3))
            corner(a(2)) = corner(a(2)) + 1
            v(3) = node_id(corner(1), corner(2), corner(3))
            corner(a(3)) = corner(a(3)) + 1
            v(4) = node_id(corner(1), corner(2), corner(3))
            d1 = xyz(:, v(2)) - xyz(:, v(1))
            d2 = xyz(:, v(3)) - xyz(:, v(1))
            d3 = xyz(:, v(4)) - xyz(:, v(1))
            det = d1(1) * (d2(2) * d3(3) - d2(3) * d3(2)) - d1(2) * (d2(1) * d3(3) - d2(3) * d3(1)) &
                  + d1(3) * (d2(1) * d3(2) - d2(2) * d3(1))
            if (det < 0) then
              swap = v(3)
              v(3) = v(4)
              v(4) = swap
            end if
            t = t + 1
            tets(:, t) = int(v, c_int32_t)
          end do
        end do
      end do
    end do
  end subroutine make_grid

  integer function node_id(i, j, k)
    integer, intent(in) :: i, j, k
    node_id = 1 + i + (n + 1) * (j + (n + 1) * k)
  end function node_id

  subroutine fail(message)
    character(len=*), intent(in) :: message
    write (*, '(a)') "adapt_test: FAILED: " // message
    write (*, '(a)') "last error: " // tetmesh_last_error()
    error stop 1
  end subroutine fail

end program adapt_test
